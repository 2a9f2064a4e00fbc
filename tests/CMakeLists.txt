# Tests mirror the source folders. Labels: unit, integration, smoke, regression.
include(GoogleTest)
# Each subfolder with a CMakeLists.txt holds one area's tests.
file(GLOB ISIM_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${ISIM_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
