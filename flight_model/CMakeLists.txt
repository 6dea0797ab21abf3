# The planner's flight model: the onboard agent's pilot flown over the simulator's vessel physics
# with each Monte Carlo scenario's coefficients and weather. Shoreside only (the vehicle runs the
# pilot itself, not this).
file(GLOB FLIGHT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_flight_model STATIC ${FLIGHT_SOURCES})
target_include_directories(waverley_flight_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_flight_model PUBLIC waverley_sim waverley_agent waverley_energy
                      waverley_protocol Eigen3::Eigen PRIVATE waverley_flags)
