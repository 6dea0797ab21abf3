# What the solver and the energy model both need, and nothing else: reproducible random streams,
# the standard normal distribution, enum <-> name tables and the thread-count rule. The standard
# library only, so that any module (the vehicle's included) can link it.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_core STATIC ${CORE_SOURCES})
target_include_directories(waverley_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_core PRIVATE waverley_flags)
