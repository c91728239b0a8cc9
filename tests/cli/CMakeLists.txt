# Tier 4: motionlab-cli end to end on the bundled data and the bad-input corpus.
foreach(case help dataset-info dataset-export baseline demo convert bad-input)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_cases.sh $<TARGET_FILE:motionlab-cli>
                   ${PROJECT_SOURCE_DIR}/tests/data ${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS cli
                       ENVIRONMENT "MOTIONLAB_DATA_DIR=${MOTIONLAB_SOURCE_DATA_DIR}")
endforeach()
