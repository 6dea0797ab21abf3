# waverley-agent: the onboard program. Links the agent, its HTTP link and (for --sim) the plant
# simulator: protocol and energy_model underneath, no Ceres, NLopt, planner or server code.
add_executable(waverley-agent main.cpp agent_arguments.cpp plan_fetch.cpp)
target_link_libraries(waverley-agent PRIVATE waverley_agent waverley_agent_link waverley_sim
                      CLI11::CLI11 Threads::Threads waverley_flags)
