# Core energy model: dynamics, allocation, power, trajectories, environment, Monte Carlo matrix.
# Eigen and Threads only, so that the onboard agent can link it.
file(GLOB ENERGY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_energy STATIC ${ENERGY_SOURCES})
target_include_directories(waverley_energy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_energy PUBLIC waverley_core waverley_protocol Eigen3::Eigen
                      Threads::Threads PRIVATE waverley_flags)

# A shoreside library over the energy model: the sources of src/<folder>, its public headers in
# src/<folder>/include (same include paths, waverley/energy_model/...) so that only targets
# linking it see them, and the third-party optimiser it needs (private). A vehicle-only build
# (WAVERLEY_BUILD_SHORESIDE=OFF) then needs neither Ceres nor NLopt.
function(waverley_energy_shoreside_library name folder optimiser)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${folder}/*.cpp)
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/${folder}/include)
  target_link_libraries(${name} PUBLIC waverley_energy PRIVATE ${optimiser} waverley_flags)
endfunction()

if(WAVERLEY_BUILD_SHORESIDE)
  # Identification from data (Ceres) and optimisation over the model (NLopt).
  waverley_energy_shoreside_library(waverley_identification identification Ceres::ceres)
  waverley_energy_shoreside_library(waverley_optimisation optimisation NLopt::nlopt)
endif()
