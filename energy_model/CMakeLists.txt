# Core energy model: dynamics, allocation, power, trajectories, environment, Monte Carlo matrix.
# Eigen and Threads only, so that the onboard agent can link it.
file(GLOB ENERGY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_energy STATIC ${ENERGY_SOURCES})
target_include_directories(waverley_energy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_energy PUBLIC waverley_core waverley_protocol Eigen3::Eigen
                      Threads::Threads PRIVATE waverley_flags)

# The shoreside libraries keep their public headers beside their sources (same include paths,
# waverley/energy_model/...), so that only targets linking them see them and a vehicle-only build
# (WAVERLEY_BUILD_SHORESIDE=OFF) needs neither Ceres nor NLopt.
if(WAVERLEY_BUILD_SHORESIDE)
  # Identification from data (Ceres).
  file(GLOB IDENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/identification/*.cpp)
  add_library(waverley_identification STATIC ${IDENT_SOURCES})
  target_include_directories(waverley_identification
                             PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/identification/include)
  target_link_libraries(waverley_identification PUBLIC waverley_energy PRIVATE Ceres::ceres
                        waverley_flags)

  # Optimisation over the model (NLopt).
  file(GLOB OPT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/optimisation/*.cpp)
  add_library(waverley_optimisation STATIC ${OPT_SOURCES})
  target_include_directories(waverley_optimisation
                             PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/optimisation/include)
  target_link_libraries(waverley_optimisation PUBLIC waverley_energy PRIVATE NLopt::nlopt
                        waverley_flags)
endif()
