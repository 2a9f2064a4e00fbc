# A C++ program built outside InterceptSim against an installed copy of it, linking the exported
# C++ libraries: loads a scenario (InterceptSim::isim_scenarios), flies it
# (InterceptSim::isim_flight) and prints its name and result. Linking InterceptSim::isim_campaign
# too checks that the whole exported link interface resolves. Configure with
# -DCMAKE_PREFIX_PATH=<prefix>.
cmake_minimum_required(VERSION 3.20)
project(outside_cxx LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(InterceptSim 0.1 REQUIRED)
add_executable(outside_cxx main.cpp)
target_link_libraries(outside_cxx PRIVATE InterceptSim::isim_flight InterceptSim::isim_campaign)
# Where the installed shipped scenarios are, from the package.
target_compile_definitions(outside_cxx PRIVATE ISIM_INSTALLED_DATA_DIR="${InterceptSim_DATA_DIR}")
