# The `waverley` operator command: one file per subcommand.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(waverley ${CLI_SOURCES})
target_link_libraries(waverley PRIVATE waverley_protocol waverley_energy waverley_identification
                      waverley_optimisation waverley_solver waverley_planner waverley_mission_sim
                      waverley_campaign CLI11::CLI11 Threads::Threads
                      waverley_flags)
