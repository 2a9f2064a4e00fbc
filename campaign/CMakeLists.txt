# campaign/: Monte-Carlo campaigns: the runs on J threads and MPI ranks, the ordered writer of
# runs.csv and the traces, --resume and the crash journal it reads, the output-directory lock,
# the summary statistics, the videos of the best/median/worst runs.
add_library(isim_campaign
  src/batch.cpp
  src/batch_files.cpp
  src/campaign_summary.cpp
  src/campaign_videos.cpp
  src/crash_journal.cpp
  src/directory_lock.cpp
  src/run_one.cpp
  src/run_pool.cpp
  src/runs_csv.cpp
  src/statistics.cpp)
target_include_directories(isim_campaign PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(isim_campaign PUBLIC isim_flight isim_scenarios PRIVATE Threads::Threads nlohmann_json::nlohmann_json)
# The batch runner's MPI transport (src/batch_mpi.cpp): the isim_mpi module (libisim_mpi.so in
# ${CMAKE_BINARY_DIR}/lib, installed in lib/interceptsim), loaded only under an MPI launcher;
# only it sees mpi.h and links Open MPI.
if(ISIM_MPI)
  target_compile_definitions(isim_campaign PRIVATE ISIM_WITH_MPI)
  isim_add_runtime_module(isim_mpi SOURCES src/batch_mpi.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/src
    LINK isim_base MPI::MPI_C)
  target_compile_definitions(isim_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
