# Team orienteering on a cost matrix. Depends on no other module but core (the standard library
# only).
file(GLOB_RECURSE SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_solver STATIC ${SOLVER_SOURCES})
target_include_directories(waverley_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_solver PUBLIC waverley_core Threads::Threads PRIVATE waverley_flags)
