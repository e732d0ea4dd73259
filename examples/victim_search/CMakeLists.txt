# The search-and-rescue robot example (docs/victim_search.md).
find_package(Boost 1.71 REQUIRED)

add_library(victim_search_sim STATIC
  world.cpp sensors.cpp path_planner.cpp frontier.cpp robot.cpp estimators.cpp operators.cpp
  frontier_explorer.cpp mission.cpp welch_t_test.cpp experiment.cpp report.cpp calibration.cpp safety.cpp)
target_include_directories(victim_search_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(victim_search_sim PUBLIC Boost::headers fmt::fmt Threads::Threads PRIVATE ipomdpc_warnings)

# ---- The robot's policies, compiled from models/ by ipomdpc at build time ------------------------
# The model's parameters estimated from this simulator's logs (calibration.hpp), with
#   victim_search_experiment --calibrate --runs 20 --seed 7
# (seeds 7000..7019, disjoint from the experiment's 1000..1029). Rerun it after changing the
# simulator and paste its output here.
set(VICTIM_SEARCH_CALIBRATION
  -Dexploit_gain=0.04298 -Dexplore_loss=0.06713 -Dfrontier_loss=0.02638
  -Dfind_exploit=0.009607 -Dfind_explore=0.02619 -Dfind_frontier=0.006761)
set(VICTIM_SEARCH_PERSIST -Dpersist=0.9442)
# The latent-type model's own numbers (the second line of --calibrate): the simulated novice's
# persistence, S_e's moves against the operator's mode and its multi-level jumps.
set(VICTIM_SEARCH_LATENT -Dnovice_persist=0.9359 -Dexploit_loss=0.03222 -Dexplore_gain=0.06767
  -Dfrontier_gain=0.03255 -Djump=0.003278)
# The exact solver: with per-tick find rates near 0.01 the policies differ by 1e-4 in value, below
# the point-based solvers' default gap (which give always-follow here).
set(VICTIM_SEARCH_SOLVER --solver incprune)
# The policies are thresholds (seize when the operator exploits and S_e >= k); the grid is fine
# enough to show every k the calibrated model has (docs/victim_search.md lists them).
set(VICTIM_SEARCH_COSTS 0 0.005 0.01 0.015 0.02 0.025 0.03 0.04 0.05 0.06)

set(_vs_names "")
set(_vs_descriptions "")
# victim_search_policy(NAME MODEL DESCRIPTION [ipomdpc compile options...])
function(victim_search_policy name model description)
  set(ns vs_policy_${name})
  ipomdpc_compile(TARGET victim_search_policy_${name} MODELS ${PROJECT_SOURCE_DIR}/models/${model}
                  OPTIONS --namespace ${ns} --safe-action follow ${ARGN})
  get_filename_component(header ${model} NAME_WE)
  set(VS_NAME ${name})
  set(VS_DESCRIPTION "${description}")
  set(VS_HEADER ${header}.hpp)
  set(VS_NAMESPACE ${ns})
  configure_file(compiled_policy.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/compiled_policy_${name}.cpp @ONLY)
  # One object library per policy: each sees only its own generated header.
  add_library(victim_search_policy_${name}_obj OBJECT ${CMAKE_CURRENT_BINARY_DIR}/compiled_policy_${name}.cpp)
  target_include_directories(victim_search_policy_${name}_obj PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(victim_search_policy_${name}_obj PRIVATE victim_search_policy_${name} ipomdpc_warnings)
  set(_vs_names ${_vs_names} ${name} PARENT_SCOPE)
  set(_vs_descriptions ${_vs_descriptions} "${description}" PARENT_SCOPE)
endfunction()

victim_search_policy(paper victim_search.ipomdp
  "models/victim_search.ipomdp (the paper's model), parameters calibrated to this simulator"
  ${VICTIM_SEARCH_SOLVER} ${VICTIM_SEARCH_CALIBRATION} ${VICTIM_SEARCH_PERSIST})
victim_search_policy(paper_defaults victim_search.ipomdp
  "models/victim_search.ipomdp with the model's own default parameters (not calibrated)"
  ${VICTIM_SEARCH_SOLVER})
victim_search_policy(latent_type victim_search_operators.ipomdp
  "models/victim_search_operators.ipomdp: latent operator type (novice/intermediate/expert), calibrated"
  --precision 1e-5 ${VICTIM_SEARCH_CALIBRATION} ${VICTIM_SEARCH_LATENT})
# The same three operator types as planners (an intentional model: each type's policy is the
# softmax of its own Q values, solved by the compiler at level 0), with the calibrated task
# dynamics; the types differ in rationality only (docs/language.md section 4).
victim_search_policy(planners victim_search_planners.ipomdp
  "models/victim_search_planners.ipomdp: the three operator types as planners (rationality 0.5/2/8), calibrated"
  --precision 1e-5 ${VICTIM_SEARCH_CALIBRATION} -Dexploit_loss=0.03222 -Dexplore_gain=0.06767
  -Dfrontier_gain=0.03255 -Djump=0.003278)
foreach(cost IN LISTS VICTIM_SEARCH_COSTS)
  string(REPLACE "." "_" cost_id ${cost})
  victim_search_policy(cost_${cost_id} victim_search_cost.ipomdp
    "models/victim_search_cost.ipomdp, calibrated, -D seize_cost=${cost}"
    ${VICTIM_SEARCH_SOLVER} ${VICTIM_SEARCH_CALIBRATION} ${VICTIM_SEARCH_PERSIST} -Dseize_cost=${cost})
endforeach()

# The safety initiative (safety.hpp, the --safety run mode): models/safety_initiative.ipomdp with
# its parameters estimated from this simulator's per-tick logs (the third line of --calibrate;
# calibration.hpp). The simulator reads the joystick exactly (joystick_accuracy = 1), so the model
# is fully observed and the exact solver takes a fraction of a second (a 2-node graph).
set(VICTIM_SEARCH_SAFETY_CALIBRATION
  -Dcommand_persist=0.9229 -Dapproach=0.2484 -Dapproach_clear=0.01876 -Dretreat=0.09649
  -Dretreat_command=0.3022 -Ddrift=0.05346 -Ddrift_clear=0.01984 -Dbearing_change=0.1494
  -Dbump_towards=0.6311 -Dbump_other=0.1198 -Dbump_seize=0.08934 -Djoystick_accuracy=1)
ipomdpc_compile(TARGET victim_search_policy_safety MODELS ${PROJECT_SOURCE_DIR}/models/safety_initiative.ipomdp
                OPTIONS --namespace vs_safety --safe-action follow --solver incprune ${VICTIM_SEARCH_SAFETY_CALIBRATION})

# Both initiatives from one policy (combined.hpp, the --combined run mode): models/search_and_safety.ipomdp
# with the simulator's four clearance levels (-D distances=4) and its parameters per 0.2 s tick
# estimated from this simulator's tick logs (the fourth line of --calibrate; calibration.hpp).
set(VICTIM_SEARCH_COMBINED_CALIBRATION
  -Dpersist=0.9882 -Dexploit_gain=0.01085 -Dexplore_loss=0.02074 -Dfrontier_loss=0.007569
  -Dfind_exploit=0.002124 -Dfind_explore=0.004682 -Dfind_frontier=0.00135 -Dcommand_persist=0.9201
  -Dapproach=0.2128 -Dapproach_clear=0.01868 -Dretreat=0.07448 -Dretreat_command=0.2972 -Dretreat_seize=0.08291
  -Dapproach_seize=0.01628 -Ddrift=0.04694 -Ddrift_clear=0.0156 -Dbearing_change=0.141 -Dbump_towards=0.645
  -Dbump_other=0.1207 -Dbump_avoid=0.09238 -Dbump_seize=0.3581 -Djoystick_accuracy=1)
# The rewards are the two separate models' in one unit, a tick of the operator's progress: the
# safety model's (progress 1 per tick followed out of contact, takeover 0.5, collision 20) and a
# victim worth 10,000 ticks (2,000 s, over three missions of the operator's driving), so that victims
# come first as in the search model, which charges nothing for seizing. Then the safety part avoids
# as the safety policy does (at contact unless the command leads away, at < 0.25 m when it heads in)
# and the search part seizes an exploiting operator at S_e >= 5 (per tick). These are choices, not
# estimates (docs/victim_search.md: with the separate models' costs as they are, takeover 0.5 per
# avoid and 0 per seize, seizing is the cheapest way away from an obstacle: 1,100 seizures per
# expert run, 1.6 victims; with one small takeover cost and no progress reward the robot steers
# away at every wall and the expert stalls, 1.2 victims).
set(VICTIM_SEARCH_COMBINED_COSTS -Dprogress=1 -Dtakeover_cost=0.5 -Dvictim_reward=10000)
# The simulator reads the joystick exactly (joystick_accuracy = 1), so every factor is observed
# and the model is an MDP: --solver mdp solves it exactly (value iteration on its 2,560 states to
# the exact solvers' epsilon; deterministic, about 3 CPU s) into a 3-node graph, one node per
# action, optimal from every state. A point-based solver's graph is rooted at b0 instead: an
# observation its plans never reached from b0 (S_e above 2 in the first seconds, which the
# simulator shows) sends it back to the start node, where it then stays.
ipomdpc_compile(TARGET victim_search_policy_combined MODELS ${PROJECT_SOURCE_DIR}/models/search_and_safety.ipomdp
                OPTIONS --namespace vs_combined --safe-action follow --solver mdp -Ddistances=4
                        ${VICTIM_SEARCH_COMBINED_CALIBRATION} ${VICTIM_SEARCH_COMBINED_COSTS})

# The registry of compiled policies (policy_registry.hpp).
set(_registry "// Generated by examples/victim_search/CMakeLists.txt; do not edit.\n#include \"policy_registry.hpp\"\n\nnamespace victim_search {\n")
foreach(name IN LISTS _vs_names)
  string(APPEND _registry "std::unique_ptr<Policy> MakeCompiledPolicy_${name}();\n")
endforeach()
string(APPEND _registry "\nconst std::vector<PolicyChoice>& CompiledPolicies() {\n  static const std::vector<PolicyChoice> policies = {\n")
list(LENGTH _vs_names _vs_count)
math(EXPR _vs_last "${_vs_count} - 1")
foreach(i RANGE ${_vs_last})
  list(GET _vs_names ${i} name)
  list(GET _vs_descriptions ${i} description)
  string(APPEND _registry "      {\"${name}\", \"${description}\", MakeCompiledPolicy_${name}},\n")
endforeach()
string(APPEND _registry "  };\n  return policies;\n}\n}  // namespace victim_search\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/compiled_policies.cpp CONTENT "${_registry}" @ONLY)

set(_vs_policy_objects "")
foreach(name IN LISTS _vs_names)
  list(APPEND _vs_policy_objects $<TARGET_OBJECTS:victim_search_policy_${name}_obj>)
endforeach()
add_library(victim_search_policies STATIC ${CMAKE_CURRENT_BINARY_DIR}/compiled_policies.cpp policy_registry.cpp
            compiled_safety_policy.cpp compiled_combined_policy.cpp ${_vs_policy_objects})
target_link_libraries(victim_search_policies PUBLIC victim_search_sim
                      PRIVATE victim_search_policy_safety victim_search_policy_combined ipomdpc_warnings)
foreach(name IN LISTS _vs_names)
  add_dependencies(victim_search_policies victim_search_policy_${name})
endforeach()

# The experiment over a grid of simulator choices (--sweep, sweep_study.hpp) and the cost sweep
# (--sweep-cost) run their missions as jobs of the sweep runner (compiler/sweep/runner.hpp): local
# threads, or MPI ranks under mpirun when the runner was built with MPI.
add_library(victim_search_sweep STATIC sweep_study.cpp)
target_link_libraries(victim_search_sweep PUBLIC victim_search_policies ipomdpc_sweep_runner PRIVATE ipomdpc_warnings)

# ---- Programs --------------------------------------------------------------------------------
add_executable(victim_search_experiment experiment_main.cpp)
target_link_libraries(victim_search_experiment PRIVATE victim_search_sweep CLI11::CLI11 ipomdpc_warnings)
set_target_properties(victim_search_experiment PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(victim_search_drive drive_main.cpp)
target_link_libraries(victim_search_drive PRIVATE victim_search_policies CLI11::CLI11 ipomdpc_warnings)
set_target_properties(victim_search_drive PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(IPOMDPC_BUILD_TESTS)
  ipomdpc_add_test(victim_search_test SOURCES victim_search_test.cpp LIBS victim_search_sim)
  ipomdpc_add_test(victim_search_sweep_test SOURCES victim_search_sweep_test.cpp LIBS victim_search_sweep)
  # A bad --sweep spec: a clear error and the usage status 2, before any mission runs.
  foreach(_vs_bad "bogus=1,2|unknown sweep name 'bogus'" "frontier=closest|frontier=closest: expected largest, nearest or utility")
    string(REPLACE "|" ";" _vs_bad "${_vs_bad}")
    list(GET _vs_bad 0 _vs_spec)
    list(GET _vs_bad 1 _vs_message)
    string(REGEX REPLACE "[^a-z]" "_" _vs_id "${_vs_spec}")
    add_test(NAME victim_search_sweep_bad_spec_${_vs_id}
             COMMAND sh -c "\"$0\" --sweep \"$1\" --out \"$2\" -q; echo \"exit status $?\""
                     $<TARGET_FILE:victim_search_experiment> ${_vs_spec} ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad_spec)
    set_tests_properties(victim_search_sweep_bad_spec_${_vs_id} PROPERTIES
      PASS_REGULAR_EXPRESSION "error: --sweep ${_vs_message}.*exit status 2")
  endforeach()
  # With MPI: 2 ranks against one process (--sweep and --sweep-cost), and a killed run resumed.
  if(MPI_C_FOUND AND IPOMDPC_MPIEXEC)
    add_test(NAME victim_search_sweep_mpi COMMAND ${IPOMDPC_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_mpi_test.sh
             $<TARGET_FILE:victim_search_experiment> ${IPOMDPC_MPIEXEC} ${CMAKE_CURRENT_BINARY_DIR}/sweep_mpi)
    set_tests_properties(victim_search_sweep_mpi PROPERTIES TIMEOUT 300)
  endif()
  ipomdpc_add_test(victim_search_policy_test SOURCES victim_search_policy_test.cpp
                   LIBS victim_search_policies victim_search_policy_paper)
  # The terminal mode, scripted: turning on the spot (a = turn left, then 4 ticks of nothing,
  # repeated) reads as exploiting; once the area is 30% seen the compiled policy seizes (S_e >= 3,
  # the calibrated model's threshold, bench/victim_search/value_iteration.py).
  string(REPEAT "a...." 60 _vs_spin_keys)
  add_test(NAME victim_search_drive_seizes COMMAND victim_search_drive --keys ${_vs_spin_keys} --mission-time 60)
  set_tests_properties(victim_search_drive_seizes PROPERTIES
    PASS_REGULAR_EXPRESSION "a_H=exploit, S_e=[3-9], S_v=0} -> seize.*mission over: [0-9]+ of 10 victims found, 1 seizures")
endif()
