# The simulated plant: a vessel with the true (drawn) hull, thrusters with lag, a battery with
# internal resistance, wind gusts, current and noisy sensors, behind the agent's VehicleIo, so
# that the onboard loop runs unchanged against it.
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_sim STATIC ${SIM_SOURCES})
target_include_directories(waverley_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_sim PUBLIC waverley_agent waverley_energy waverley_protocol
                      Eigen3::Eigen PRIVATE waverley_flags)
