# The onboard energy forecaster's building blocks (issue 13): the paper's network (latent layer,
# LSTM, dense layer with dropout, output) with BPTT and Adam on Eigen, the ARX baseline, the
# model file and the reliable-horizon figure. Onboard code: protocol (JSON reading) and Eigen
# only, no Ceres, NLopt, HTTP or server code.
file(GLOB FORECAST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_forecast STATIC ${FORECAST_SOURCES})
target_include_directories(waverley_forecast PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_forecast PUBLIC waverley_protocol Eigen3::Eigen Threads::Threads
                      PRIVATE waverley_flags)
