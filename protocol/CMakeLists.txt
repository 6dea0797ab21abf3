# Wire types, their JSON form and validation. Depends on nlohmann-json and GeographicLib (UTM).
file(GLOB PROTOCOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# The vessel presets in examples/vessels are compiled in, so that "waverley-asv" resolves
# without a file path.
file(GLOB VESSEL_PRESETS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/vessels/*.json)
set(PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/vessel_presets_data.cpp)
add_custom_command(
  OUTPUT ${PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PRESETS_CPP} "-DFILES=${VESSEL_PRESETS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  DEPENDS ${VESSEL_PRESETS} ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  COMMENT "Embedding vessel presets"
  VERBATIM)

add_library(waverley_protocol STATIC ${PROTOCOL_SOURCES} ${PRESETS_CPP})
target_include_directories(waverley_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_protocol PUBLIC waverley_core nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::GEOGRAPHICLIB waverley_flags)
