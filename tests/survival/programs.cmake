# ctest tests that run the real programs (survival, transfer, analyze) on a tiny size and check their outputs
# with tests/survival/compare_outputs.cmake. Include from tests/CMakeLists.txt:
#   include(${CMAKE_CURRENT_SOURCE_DIR}/survival/programs.cmake)
#
# The programs are targets of examples/, which the top-level CMakeLists.txt adds after tests/, so when this
# file is included they may not exist yet: the tests are then added at the end of the top-level directory
# (cmake_language(DEFER)), and only if the programs are built (EMBEVO_BUILD_EXAMPLES=ON).
#
# Sizes (each program runs well under a second in Release):
#   survival: --selection both --runs 2 --generations 2 --agents 3 -> 2 x 2 runs of 4 robots x 3 agents x 3 x 400
#             steps per generation; outputs written with --threads 1 and --threads 2 must be byte-identical.
#   transfer: --phase1 1 --phase2 1 --trials 2 --agents 2.
#   analyze:  on the survival --threads 1 output.

function(embevo_add_survival_program_tests)
  if(NOT TARGET survival OR NOT TARGET transfer OR NOT TARGET analyze OR NOT TARGET bounds OR
     NOT TARGET learning_curves)
    return()
  endif()
  set(script "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/compare_outputs.cmake")
  set(dir "${PROJECT_BINARY_DIR}/tests/survival_programs")
  set(tiny "--selection|both|--runs|2|--generations|2|--agents|3|--quiet")

  foreach(threads 1 2)
    add_test(NAME survival_program_threads${threads}
      COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:survival>"
        "-DARGS=${tiny}|--threads|${threads}|--out|${dir}/threads${threads}"
        "-DCLEAN=${dir}/threads${threads}" "-DOUT=${dir}/threads${threads}"
        "-DEXPECT_FILES=config.json|generations.csv|summary.json|runs/embodied_run000.csv|runs/embodied_run001.csv|runs/centralized_run000.csv|runs/centralized_run001.csv|runs/embodied_run000.json|runs/embodied_run001.json|runs/centralized_run000.json|runs/centralized_run001.json"
        -P ${script})
    set_tests_properties(survival_program_threads${threads} PROPERTIES FIXTURES_SETUP survival_program_out${threads})
  endforeach()

  # docs/OUTPUTS.md: "The same configuration and seed give byte-identical config.json, generations.csv,
  # populations/*.json ... whatever --threads is". 2 schemes x 2 runs x 2 saved generations (1: a figure's
  # generation; 2: the last) = 8 population files. config.json is compared in a test of its own.
  add_test(NAME survival_program_outputs_do_not_depend_on_threads
    COMMAND ${CMAKE_COMMAND} -DMODE=compare "-DA=${dir}/threads1" "-DB=${dir}/threads2"
      "-DFILES=generations.csv|runs/embodied_run000.csv|runs/embodied_run001.csv|runs/centralized_run000.csv|runs/centralized_run001.csv" -DEXPECT_POPULATIONS=8 -P ${script})
  add_test(NAME survival_program_config_json_does_not_depend_on_threads
    COMMAND ${CMAKE_COMMAND} -DMODE=compare "-DA=${dir}/threads1" "-DB=${dir}/threads2"
      "-DFILES=config.json" -DEXPECT_POPULATIONS=8 -P ${script})
  set_tests_properties(survival_program_outputs_do_not_depend_on_threads
    survival_program_config_json_does_not_depend_on_threads PROPERTIES
    FIXTURES_REQUIRED "survival_program_out1;survival_program_out2")
  # Each finished run's runs/SEL_runRRR.csv holds its rows of generations.csv: together, every row once.
  add_test(NAME survival_program_runs_make_up_generations_csv
    COMMAND ${CMAKE_COMMAND} -DMODE=runs "-DOUT=${dir}/threads2" -DEXPECT_RUNS=4 -P ${script})
  set_tests_properties(survival_program_runs_make_up_generations_csv PROPERTIES
    FIXTURES_REQUIRED survival_program_out2)

  # The written config.json is a valid --config file that reproduces the run: the same rows and populations.
  add_test(NAME survival_program_config_json_reproduces_the_run
    COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:survival>"
      "-DARGS=--config|${dir}/threads1/config.json|--selection|both|--quiet|--out|${dir}/from_config_json"
      "-DCLEAN=${dir}/from_config_json" "-DOUT=${dir}/from_config_json" "-DEXPECT_FILES=generations.csv"
      -P ${script})
  set_tests_properties(survival_program_config_json_reproduces_the_run PROPERTIES
    FIXTURES_REQUIRED survival_program_out1 FIXTURES_SETUP survival_program_out_from_config)
  add_test(NAME survival_program_config_json_reproduces_the_outputs
    COMMAND ${CMAKE_COMMAND} -DMODE=compare "-DA=${dir}/threads1" "-DB=${dir}/from_config_json"
      "-DFILES=generations.csv|config.json" -DEXPECT_POPULATIONS=8 -P ${script})
  set_tests_properties(survival_program_config_json_reproduces_the_outputs PROPERTIES
    FIXTURES_REQUIRED "survival_program_out1;survival_program_out_from_config")

  # One row per scheme x run x generation: 1 header + 2 x 2 x 2 = 9 lines.
  add_test(NAME survival_program_generations_csv
    COMMAND ${CMAKE_COMMAND} -DMODE=csv "-DFILE=${dir}/threads1/generations.csv" -DLINES=9
      "-DHEADER_PREFIX=run,selection,generation," -P ${script})
  set_tests_properties(survival_program_generations_csv PROPERTIES FIXTURES_REQUIRED survival_program_out1)

  # A bad --config: a non-zero exit, one line on stderr naming the file and the key, no output folder.
  set(bad "${dir}/bad_config")
  add_test(NAME survival_program_rejects_unknown_config_key
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:survival>"
      "-DCONFIG_FILE=${dir}/unknown_key.json" "-DCONFIG_TEXT={\"vision\": {\"fov\": 70}}"
      "-DARGS=--config|${dir}/unknown_key.json|--out|${bad}|--quiet"
      "-DEXPECT_IN_STDERR=${dir}/unknown_key.json|vision.fov: unknown key" "-DNOT_CREATED=${bad}" -P ${script})
  add_test(NAME survival_program_rejects_wrong_config_type
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:survival>"
      "-DCONFIG_FILE=${dir}/wrong_type.json" "-DCONFIG_TEXT={\"evolution\": {\"generations\": \"many\"}}"
      "-DARGS=--config|${dir}/wrong_type.json|--out|${bad}|--quiet"
      "-DEXPECT_IN_STDERR=${dir}/wrong_type.json|evolution.generations" "-DNOT_CREATED=${bad}" -P ${script})
  add_test(NAME survival_program_rejects_missing_config_file
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:survival>"
      "-DARGS=--config|${dir}/no_such_config.json|--out|${bad}|--quiet"
      "-DEXPECT_IN_STDERR=${dir}/no_such_config.json" "-DNOT_CREATED=${bad}" -P ${script})
  add_test(NAME survival_program_rejects_bad_flag
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:survival>"
      "-DARGS=--generations|0|--out|${bad}" "-DEXPECT_IN_STDERR=--generations" "-DNOT_CREATED=${bad}"
      -P ${script})
  # Values that each key's range admits but the run cannot use must be rejected before anything is written
  # (survival.cpp: "Validate the whole configuration before any long work starts").
  add_test(NAME survival_program_rejects_zero_greedy_threshold_before_writing
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:survival>"
      "-DCONFIG_FILE=${dir}/zero_greedy.json" "-DCONFIG_TEXT={\"learning\": {\"greedy_threshold\": 0}}"
      "-DARGS=--config|${dir}/zero_greedy.json|--out|${bad}|--quiet"
      "-DEXPECT_IN_STDERR=greedy_threshold" "-DNOT_CREATED=${bad}" -P ${script})
  add_test(NAME survival_program_rejects_initial_energy_above_max_before_writing
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:survival>"
      "-DCONFIG_FILE=${dir}/energy.json" "-DCONFIG_TEXT={\"evolution\": {\"initial_energy\": 600}}"
      "-DARGS=--config|${dir}/energy.json|--out|${bad}|--quiet"
      "-DEXPECT_IN_STDERR=initial_energy" "-DNOT_CREATED=${bad}" -P ${script})
  # These share the scratch folder ${bad}: one at a time.
  set_tests_properties(survival_program_rejects_unknown_config_key survival_program_rejects_wrong_config_type
    survival_program_rejects_missing_config_file survival_program_rejects_bad_flag
    survival_program_rejects_zero_greedy_threshold_before_writing
    survival_program_rejects_initial_energy_above_max_before_writing PROPERTIES
    RESOURCE_LOCK survival_program_bad_config)

  # transfer: 1 header + 1 run x 2 shaping conditions x 2 trials x 2 robots = 9 lines.
  add_test(NAME transfer_program
    COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:transfer>"
      "-DARGS=--phase1|1|--phase2|1|--trials|2|--agents|2|--quiet|--out|${dir}/transfer"
      "-DCLEAN=${dir}/transfer" "-DOUT=${dir}/transfer"
      "-DEXPECT_FILES=config.json|transfer.csv|transfer_summary.json" -P ${script})
  set_tests_properties(transfer_program PROPERTIES FIXTURES_SETUP transfer_program_out)
  add_test(NAME transfer_program_csv
    COMMAND ${CMAKE_COMMAND} -DMODE=csv "-DFILE=${dir}/transfer/transfer.csv" -DLINES=9
      "-DHEADER_PREFIX=run,trial,robot,shaping,matings,batteries,steps_lived" -P ${script})
  set_tests_properties(transfer_program_csv PROPERTIES FIXTURES_REQUIRED transfer_program_out)

  # transfer's golden output (docs/RESULTS.md's transfer test in small): 2 runs of 5 + 5 generations, 5 test
  # lifetimes per condition. It covers matings in both conditions, early deaths and full lifetimes. Written with
  # 2 threads and with 1: transfer.csv and config.json must not depend on the thread count, and must be the
  # stored ones (a change of the model regenerates them: EMBEVO_UPDATE_GOLDEN=1 ctest -R transfer_golden).
  set(transfer_golden "--runs|2|--trials|5|--phase1|5|--phase2|5|--seed|1|--quiet")
  set(transfer_golden_dir "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/golden/transfer")
  if(EMBEVO_PORTABLE_MATH)  # other bits than the C library's, the same on every platform
    set(transfer_golden_dir "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/golden/portable/transfer")
  endif()
  foreach(threads 1 2)
    add_test(NAME transfer_golden_threads${threads}
      COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:transfer>"
        "-DARGS=${transfer_golden}|--threads|${threads}|--out|${dir}/transfer_golden${threads}"
        "-DCLEAN=${dir}/transfer_golden${threads}" "-DOUT=${dir}/transfer_golden${threads}"
        "-DEXPECT_FILES=config.json|transfer.csv|transfer_summary.json" -P ${script})
    set_tests_properties(transfer_golden_threads${threads} PROPERTIES FIXTURES_SETUP transfer_golden_out${threads})
    add_test(NAME transfer_golden_output_threads${threads}
      COMMAND ${CMAKE_COMMAND} -DMODE=golden "-DOUT=${dir}/transfer_golden${threads}"
        "-DGOLDEN=${transfer_golden_dir}" "-DFILES=transfer.csv|config.json" -P ${script})
    set_tests_properties(transfer_golden_output_threads${threads} PROPERTIES
      FIXTURES_REQUIRED transfer_golden_out${threads})
  endforeach()

  # bounds: 2 controllers x 3 lifetimes x 4 robots = 24 rows; learning_curves on a saved population of the
  # survival run: 1200 steps in bins of 300 = 4 rows.
  add_test(NAME bounds_program
    COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:bounds>"
      "-DARGS=--lifetimes|3|--controllers|oracle_forager,oracle_mater|--threads|2|--quiet|--out|${dir}/bounds"
      "-DCLEAN=${dir}/bounds" "-DOUT=${dir}/bounds" "-DEXPECT_FILES=bounds.csv|bounds_summary.json" -P ${script})
  set_tests_properties(bounds_program PROPERTIES FIXTURES_SETUP bounds_program_out)
  add_test(NAME bounds_program_csv
    COMMAND ${CMAKE_COMMAND} -DMODE=csv "-DFILE=${dir}/bounds/bounds.csv" -DLINES=25
      "-DHEADER_PREFIX=controller,lifetime,robot,captures,matings" -P ${script})
  set_tests_properties(bounds_program_csv PROPERTIES FIXTURES_REQUIRED bounds_program_out)
  add_test(NAME bounds_program_rejects_an_unknown_controller
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:bounds>"
      "-DARGS=--controllers|psychic|--out|${dir}/bounds_bad" "-DEXPECT_IN_STDERR=psychic"
      "-DNOT_CREATED=${dir}/bounds_bad" -P ${script})
  add_test(NAME learning_curves_program
    COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:learning_curves>"
      "-DARGS=--population|${dir}/threads1/populations/embodied_run000_gen0002.json|--agents|3|--trials|4|--bin|300|--quiet|--out|${dir}/curves"
      "-DCLEAN=${dir}/curves" "-DOUT=${dir}/curves" "-DEXPECT_FILES=learning_curve.csv" -P ${script})
  set_tests_properties(learning_curves_program PROPERTIES FIXTURES_REQUIRED survival_program_out1
    FIXTURES_SETUP learning_curves_out)
  add_test(NAME learning_curves_program_csv
    COMMAND ${CMAKE_COMMAND} -DMODE=csv "-DFILE=${dir}/curves/learning_curve.csv" -DLINES=5
      "-DHEADER_PREFIX=bin_start,bin_end,captures_per_bin" -P ${script})
  set_tests_properties(learning_curves_program_csv PROPERTIES FIXTURES_REQUIRED learning_curves_out)

  # analyze on the survival output: 2 schemes x 2 saved generations = 4 (selection, generation) groups.
  add_test(NAME analyze_program
    COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:analyze>" "-DARGS=${dir}/threads1"
      "-DOUT=${dir}/threads1/analysis"
      "-DEXPECT_FILES=fig5_selection_policy.csv|fig6_foraging_potential.csv|fig7_mating_potential.csv"
      -P ${script})
  set_tests_properties(analyze_program PROPERTIES FIXTURES_REQUIRED survival_program_out1
    FIXTURES_SETUP analyze_program_out)
  add_test(NAME analyze_program_rejects_a_folder_without_run
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:analyze>" "-DARGS=${dir}/no_such_run"
      "-DEXPECT_IN_STDERR=${dir}/no_such_run" -P ${script})
  # Figure 5, per group: S1 battery 0..120 cm (25) x robot 0..80 cm (17) = 425, S2 25 x 25 = 625, S3 25,
  # S4 robot 0..120 cm 25, S5 robot 0..80 cm 17: 1117; 1 + 4 x 1117 = 4469 lines.
  # Figure 6, per group: distance 0..120 cm (25) x angle -75..75 deg (31) = 775; 1 + 4 x 775 = 3101 lines.
  # Figure 7, per group, the best run only: face 17 x 31 = 527 + tail LED 25 x 31 = 775 = 1302;
  # 1 + 4 x 1302 = 5209 lines.
  foreach(figure "fig5_selection_policy|4469|selection,generation,state_type,battery_cm,robot_cm,"
                 "fig6_foraging_potential|3101|selection,generation,angle_deg,distance_cm,"
                 "fig7_mating_potential|5209|selection,run,generation,target,angle_deg,distance_cm,")
    string(REPLACE "|" ";" parts "${figure}")
    list(GET parts 0 name)
    list(GET parts 1 lines)
    list(GET parts 2 header)
    add_test(NAME analyze_program_${name}
      COMMAND ${CMAKE_COMMAND} -DMODE=csv "-DFILE=${dir}/threads1/analysis/${name}.csv" -DLINES=${lines}
        "-DHEADER_PREFIX=${header}" -P ${script})
    set_tests_properties(analyze_program_${name} PROPERTIES FIXTURES_REQUIRED analyze_program_out)
  endforeach()
  # analyze writes into the threads1 folder, which the comparison reads (it does not look into analysis/).

  # Bad input to the real programs (tests/survival/programs/bad_inputs.cpp): exit code 2, one line, nothing left.
  add_executable(test_survival_programs_bad_inputs ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/programs/bad_inputs.cpp)
  target_link_libraries(test_survival_programs_bad_inputs PRIVATE embevo_catch_main)
  add_dependencies(test_survival_programs_bad_inputs survival transfer analyze scene bounds learning_curves)
  add_test(NAME test_survival_programs_bad_inputs COMMAND test_survival_programs_bad_inputs)
  set_tests_properties(test_survival_programs_bad_inputs PROPERTIES
    ENVIRONMENT "EMBEVO_PROGRAM_DIR=$<TARGET_FILE_DIR:survival>")

  # Scale-out (docs/CLUSTER.md, tests/survival/scale_out.sh): 3 shards merged, and a job killed (kill -9) at 8
  # moments and resumed, are byte-identical to the one job except the wall-clock fields; what --merge, --resume
  # and --shard refuse; a sweep's points are the jobs of their configs, its shards merge, it resumes.
  find_program(EMBEVO_BASH bash REQUIRED)
  set(scale_out "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/scale_out.sh")
  add_test(NAME survival_scale_out_shards_merge_to_one_job
    COMMAND ${EMBEVO_BASH} ${scale_out} shards $<TARGET_FILE:survival> ${dir}/scale_out_shards)
  add_test(NAME survival_scale_out_killed_and_resumed
    COMMAND ${EMBEVO_BASH} ${scale_out} kill $<TARGET_FILE:survival> ${dir}/scale_out_kill 8 12345)
  add_test(NAME survival_scale_out_refusals
    COMMAND ${EMBEVO_BASH} ${scale_out} errors $<TARGET_FILE:survival> ${dir}/scale_out_errors)
  add_test(NAME survival_scale_out_sweep
    COMMAND ${EMBEVO_BASH} ${scale_out} sweep $<TARGET_FILE:survival> ${dir}/scale_out_sweep)
  # A timeout: these tests start and kill many processes, and a hang (one was found in survival_mpi) should fail
  # the test in minutes, not hold CI until its limit. Each takes seconds; under the sanitizers up to a minute (58 s).
  set_tests_properties(survival_scale_out_shards_merge_to_one_job survival_scale_out_killed_and_resumed
    survival_scale_out_refusals survival_scale_out_sweep PROPERTIES LABELS scale_out TIMEOUT 300)
  # scripts/side_by_side.sh refuses bad arguments in one line naming them, before it builds anything.
  set(side_by_side "${PROJECT_SOURCE_DIR}/scripts/side_by_side.sh")
  add_test(NAME side_by_side_rejects_bad_rounds
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=${EMBEVO_BASH}" "-DARGS=${side_by_side}|--rounds|x|HEAD"
      "-DEXPECT_IN_STDERR=--rounds|positive integer" -P ${script})
  add_test(NAME side_by_side_rejects_unknown_commit
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=${EMBEVO_BASH}" "-DARGS=${side_by_side}|no-such-commit-0"
      "-DEXPECT_IN_STDERR=REV|no-such-commit-0" -P ${script})
  add_test(NAME side_by_side_rejects_unknown_option
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=${EMBEVO_BASH}" "-DARGS=${side_by_side}|--frobnicate|HEAD"
      "-DEXPECT_IN_STDERR=--frobnicate" -P ${script})
  add_test(NAME side_by_side_rejects_missing_program
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=${EMBEVO_BASH}"
      "-DARGS=${side_by_side}|--programs|$<TARGET_FILE:survival>|${dir}/no-such-program"
      "-DEXPECT_IN_STDERR=--programs|no-such-program" -P ${script})
  add_test(NAME side_by_side_rejects_programs_with_cmake
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=${EMBEVO_BASH}"
      "-DARGS=${side_by_side}|--cmake|-DX=1|--programs|$<TARGET_FILE:survival>|$<TARGET_FILE:survival>"
      "-DEXPECT_IN_STDERR=--cmake|builds nothing" -P ${script})
  # --programs times two built programs: the same program on the same model writes the same generations.csv,
  # and on another model (--this-config) another one; each round's ratio and their median are reported.
  set(side_tiny --rounds 2 --programs $<TARGET_FILE:survival> $<TARGET_FILE:survival> --runs 1 --generations 2
    --agents 3)
  add_test(NAME side_by_side_programs_same_model COMMAND ${EMBEVO_BASH} ${side_by_side} ${side_tiny})
  add_test(NAME side_by_side_programs_other_model
    COMMAND ${EMBEVO_BASH} ${side_by_side} --this-config
      ${PROJECT_SOURCE_DIR}/examples/survival/presets/first_model.json ${side_tiny})
  set(side_rounds "round 2  this / base = [0-9.]+\n.*rounds: this / base median [0-9.]+, range [0-9.]+-[0-9.]+ over 2")
  set_tests_properties(side_by_side_programs_same_model PROPERTIES
    PASS_REGULAR_EXPRESSION "${side_rounds} rounds\ngenerations.csv: identical")
  set_tests_properties(side_by_side_programs_other_model PROPERTIES
    PASS_REGULAR_EXPRESSION "${side_rounds} rounds\ngenerations.csv: different")
  # survival_mpi on 3 ranks (2 cores here: --oversubscribe; CI runs as root: --allow-run-as-root, which mpirun
  # accepts from any user) = survival; its shards merged = survival; a resume on 3 ranks = survival.
  if(TARGET survival_mpi AND MPIEXEC_EXECUTABLE)
    add_test(NAME survival_mpi_equals_survival
      COMMAND ${EMBEVO_BASH} ${scale_out} mpi $<TARGET_FILE:survival_mpi> ${MPIEXEC_EXECUTABLE} ${dir}/scale_out_mpi
        --oversubscribe --allow-run-as-root)
    set_tests_properties(survival_mpi_equals_survival PROPERTIES LABELS "scale_out;mpi" TIMEOUT 300)
    if(EMBEVO_SANITIZE)
      # Open MPI's own allocations outlive MPI_Finalize by design; LeakSanitizer would report them as ours.
      set_tests_properties(survival_mpi_equals_survival PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
  endif()

  # docs/CONFIG.md is generated from the config description (config_doc): the committed file must be its output.
  if(TARGET config_doc)
    add_test(NAME config_doc_matches_docs_CONFIG_md
      COMMAND ${CMAKE_COMMAND} -DMODE=generated "-DPROGRAM=$<TARGET_FILE:config_doc>"
        "-DEXPECTED=${PROJECT_SOURCE_DIR}/docs/CONFIG.md" "-DOUT=${dir}/CONFIG.md" -P ${script})
  endif()
endfunction()

if(TARGET survival)
  embevo_add_survival_program_tests()
else()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL embevo_add_survival_program_tests)
endif()
