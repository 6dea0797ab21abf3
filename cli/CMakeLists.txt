# The `waverley` operator command: one file per subcommand.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(waverley ${CLI_SOURCES})
target_link_libraries(waverley PRIVATE waverley_protocol waverley_energy waverley_identification
                      waverley_optimisation waverley_solver waverley_planner waverley_mission_sim
                      waverley_campaign waverley_forecast CLI11::CLI11 Threads::Threads
                      waverley_flags)
# Campaigns scale out over MPI ranks (cli/campaign_mpi.hpp) when OpenMPI is installed; without it
# they run threaded in one process.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(waverley PRIVATE MPI::MPI_CXX)
  target_compile_definitions(waverley PRIVATE WAVERLEY_HAVE_MPI=1)
else()
  target_compile_definitions(waverley PRIVATE WAVERLEY_HAVE_MPI=0)
  message(STATUS "MPI not found: waverley campaign runs in one process")
endif()
