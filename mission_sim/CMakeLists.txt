# A mission in simulation, in one process: the planner, the onboard agent, the simulated plant and
# an in-process shore link. For `waverley sim`, campaigns and the acceptance tests; the vehicle's
# own binary does not link it (it links the planner).
file(GLOB MISSION_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_mission_sim STATIC ${MISSION_SIM_SOURCES})
target_include_directories(waverley_mission_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_mission_sim PUBLIC waverley_planner waverley_sim waverley_agent
                      PRIVATE waverley_flags)
