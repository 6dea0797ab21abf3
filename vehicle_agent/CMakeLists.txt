# Onboard building blocks (guidance, control, allocation, navigation, energy monitor, supervisor).
# Links protocol and energy_model only (Eigen and Threads): no Ceres, NLopt, HTTP or server code,
# so that it fits the vehicle's embedded computer.
file(GLOB AGENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_agent STATIC ${AGENT_SOURCES})
target_include_directories(waverley_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_agent PUBLIC waverley_protocol waverley_energy waverley_forecast
                      Eigen3::Eigen
                      Threads::Threads PRIVATE waverley_flags)
add_subdirectory(forecast)
add_subdirectory(link)
add_subdirectory(app)
