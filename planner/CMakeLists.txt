# Mission planning: mission -> energy matrix -> TOP solver -> plan. The glue the CLI and (later)
# the server share, so that neither handler holds planning logic.
file(GLOB PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_planner STATIC ${PLANNER_SOURCES})
target_include_directories(waverley_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_planner PUBLIC waverley_protocol waverley_energy waverley_solver
                      waverley_flight_model
                      PRIVATE waverley_flags)
