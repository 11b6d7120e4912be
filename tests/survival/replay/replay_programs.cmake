# ctest tests that record replays with the real programs (survival --record, transfer --record) on the tiny sizes
# of tests/survival/programs.cmake, and check what recording must not change. Included from tests/CMakeLists.txt;
# the programs may not exist yet then, so the tests are added at the end of the top-level directory, as there.
#
#   survival_record_threads{1,2}       the tiny survival run of programs.cmake, recording run 1's last 600 steps
#   survival_record_keeps_the_outputs  its generations.csv, config.json and populations are those of the run
#                                      without --record (programs.cmake's threads1)
#   survival_record_does_not_depend_on_threads   the same replay, byte for byte, with 1 and 2 threads
#   survival_record_{generation,lifetime}         the other stretches write a replay
#   survival_record_rejects_*          bad --record flags: one line on stderr naming the flag, nothing written
#   transfer_record, transfer_record_keeps_the_outputs   a phase-3 test lifetime, and transfer.csv unchanged
# The viewer's browser tests (tests/viewer/viewer.cmake) open the replays of survival_record_threads1 and
# transfer_record.

function(embevo_add_replay_program_tests)
  if(NOT TARGET survival OR NOT TARGET transfer)
    return()
  endif()
  set(script "${PROJECT_SOURCE_DIR}/tests/survival/compare_outputs.cmake")
  set(dir "${PROJECT_BINARY_DIR}/tests/replay_programs")
  set(plain "${PROJECT_BINARY_DIR}/tests/survival_programs")  # programs.cmake's outputs, without --record
  set(tiny "--selection|both|--runs|2|--generations|2|--agents|3|--quiet")  # as programs.cmake's

  foreach(threads 1 2)
    set(out "${dir}/threads${threads}")
    add_test(NAME survival_record_threads${threads}
      COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:survival>"
        "-DARGS=${tiny}|--threads|${threads}|--out|${out}|--record|${out}/replay.replay|--record-run|1|--record-last|600"
        "-DCLEAN=${out}" "-DOUT=${out}" "-DEXPECT_FILES=replay.replay|generations.csv" -P ${script})
    set_tests_properties(survival_record_threads${threads} PROPERTIES FIXTURES_SETUP survival_record_out${threads}
      LABELS replay)
  endforeach()
  add_test(NAME survival_record_keeps_the_outputs
    COMMAND ${CMAKE_COMMAND} -DMODE=compare "-DA=${plain}/threads1" "-DB=${dir}/threads1"
      "-DFILES=generations.csv|config.json" -DEXPECT_POPULATIONS=8 -P ${script})
  set_tests_properties(survival_record_keeps_the_outputs PROPERTIES
    FIXTURES_REQUIRED "survival_program_out1;survival_record_out1" LABELS replay)
  add_test(NAME survival_record_does_not_depend_on_threads
    COMMAND ${CMAKE_COMMAND} -DMODE=compare "-DA=${dir}/threads1" "-DB=${dir}/threads2"
      "-DFILES=replay.replay" -DEXPECT_POPULATIONS=8 -P ${script})
  set_tests_properties(survival_record_does_not_depend_on_threads PROPERTIES
    FIXTURES_REQUIRED "survival_record_out1;survival_record_out2" LABELS replay)

  foreach(stretch "generation|--record-generation|2|--record-robot|3|--record-time-sharing|4"
                  "lifetime|--record-generation|2|--record-robot|1|--record-agent|2")
    string(REPLACE "|" ";" parts "${stretch}")
    list(POP_FRONT parts name)
    string(REPLACE ";" "|" flags "${parts}")
    set(out "${dir}/${name}")
    add_test(NAME survival_record_${name}
      COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:survival>"
        "-DARGS=--generations|2|--agents|3|--quiet|--out|${out}|--record|${out}/replay.replay|${flags}"
        "-DCLEAN=${out}" "-DOUT=${out}" "-DEXPECT_FILES=replay.replay" -P ${script})
    set_tests_properties(survival_record_${name} PROPERTIES LABELS replay)
  endforeach()

  set(bad "${dir}/bad")
  add_test(NAME survival_record_rejects_a_flag_without_record
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:survival>"
      "-DARGS=--record-agent|1|--out|${bad}" "-DEXPECT_IN_STDERR=--record-agent: expected --record FILE with it"
      "-DNOT_CREATED=${bad}" -P ${script})
  add_test(NAME survival_record_rejects_an_agent_that_does_not_exist
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:survival>"
      "-DARGS=--agents|3|--record|${bad}/r.replay|--record-generation|1|--record-agent|3|--out|${bad}"
      "-DEXPECT_IN_STDERR=--record-agent: expected an agent in|agent 3 does not exist" "-DNOT_CREATED=${bad}" -P ${script})
  add_test(NAME transfer_record_rejects_a_trial_that_does_not_exist
    COMMAND ${CMAKE_COMMAND} -DMODE=error "-DPROGRAM=$<TARGET_FILE:transfer>"
      "-DARGS=--trials|2|--record|${bad}/r.replay|--record-trial|2|--out|${bad}"
      "-DEXPECT_IN_STDERR=--record-trial: expected a trial in|trial 2 does not exist" "-DNOT_CREATED=${bad}" -P ${script})
  set_tests_properties(survival_record_rejects_a_flag_without_record
    survival_record_rejects_an_agent_that_does_not_exist transfer_record_rejects_a_trial_that_does_not_exist
    PROPERTIES RESOURCE_LOCK replay_record_bad LABELS replay)

  # programs.cmake's transfer run, recording trial 1 with shaping.
  set(out "${dir}/transfer")
  add_test(NAME transfer_record
    COMMAND ${CMAKE_COMMAND} -DMODE=run "-DPROGRAM=$<TARGET_FILE:transfer>"
      "-DARGS=--phase1|1|--phase2|1|--trials|2|--agents|2|--quiet|--out|${out}|--record|${out}/replay.replay|--record-trial|1"
      "-DCLEAN=${out}" "-DOUT=${out}" "-DEXPECT_FILES=replay.replay|transfer.csv" -P ${script})
  set_tests_properties(transfer_record PROPERTIES FIXTURES_SETUP transfer_record_out LABELS replay)
  add_test(NAME transfer_record_keeps_the_outputs
    COMMAND ${CMAKE_COMMAND} -DMODE=compare "-DA=${plain}/transfer" "-DB=${out}" "-DFILES=transfer.csv|config.json"
      -DEXPECT_POPULATIONS=0 -P ${script})
  set_tests_properties(transfer_record_keeps_the_outputs PROPERTIES
    FIXTURES_REQUIRED "transfer_program_out;transfer_record_out" LABELS replay)
endfunction()

if(TARGET survival)
  embevo_add_replay_program_tests()
else()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL embevo_add_replay_program_tests)
endif()
