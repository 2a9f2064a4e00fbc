# isim_add_runtime_module(NAME SOURCES src... [LINK lib...] [INCLUDE dir...]): a run-time module
# (isim/base/module_loader.hpp), libNAME.so in the build tree's lib/ folder. Its own copies of
# our static libraries stay local (--exclude-libs) and only its entry point isim_module_NAME is
# exported; it is listed in the global property ISIM_MODULES (built with, and installed beside,
# everything that may load it).
function(isim_add_runtime_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LINK;INCLUDE")
  add_library(${name} MODULE ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LINK})
  if(arg_INCLUDE)
    target_include_directories(${name} PRIVATE ${arg_INCLUDE})
  endif()
  target_link_options(${name} PRIVATE -Wl,--exclude-libs,ALL)
  set_target_properties(${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_LIBRARY_OUTPUT_DIRECTORY})
  set_property(GLOBAL APPEND PROPERTY ISIM_MODULES ${name})
endfunction()
