# Outcome campaigns (issue 12): many simulated missions per policy on common random numbers,
# their statistics and plots, and threshold tuning. Shoreside only: it links the planner and the
# in-process mission simulation.
file(GLOB CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_campaign STATIC ${CAMPAIGN_SOURCES})
target_include_directories(waverley_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_campaign PUBLIC waverley_mission_sim waverley_planner
                      PRIVATE NLopt::nlopt waverley_flags)
