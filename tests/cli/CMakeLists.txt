# Tier 4: motionlab-cli end to end on the bundled data and the bad-input corpus.
foreach(case help dataset-info dataset-export baseline demo convert bad-input reliability)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_cases.sh $<TARGET_FILE:motionlab-cli>
                   ${PROJECT_SOURCE_DIR}/tests/data ${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS cli
                       ENVIRONMENT "MOTIONLAB_DATA_DIR=${MOTIONLAB_SOURCE_DATA_DIR}")
endforeach()

# The CRBM verbs (train, ais, generate) end to end, with small models.
foreach(case crbm-train crbm-ais crbm-generate crbm-bad-options crbm-bad-model)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crbm_cases.sh $<TARGET_FILE:motionlab-cli> ${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS cli TIMEOUT 120
                       ENVIRONMENT "MOTIONLAB_DATA_DIR=${MOTIONLAB_SOURCE_DATA_DIR}")
endforeach()

# The GP verbs (train, reconstruct, sample, reproduce --quick) end to end.
foreach(case train-reconstruct sequence-offset training-offsets sample bad-options reproduce-quick)
  add_test(NAME cli.gp-${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gp_cases.sh $<TARGET_FILE:motionlab-cli> ${case})
  set_tests_properties(cli.gp-${case} PROPERTIES LABELS cli TIMEOUT 300
                       ENVIRONMENT "MOTIONLAB_DATA_DIR=${MOTIONLAB_SOURCE_DATA_DIR}")
endforeach()

# The video verbs (dataset info / export of a video source, reproduce video --quick).
foreach(case info-export bad-input reproduce-quick)
  add_test(NAME cli.video-${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/video_cases.sh $<TARGET_FILE:motionlab-cli> ${case})
  set_tests_properties(cli.video-${case} PROPERTIES LABELS cli TIMEOUT 300
                       ENVIRONMENT "MOTIONLAB_DATA_DIR=${MOTIONLAB_SOURCE_DATA_DIR}")
endforeach()

# The authoring verb (author: latent paths, transitions, CRBM continuation) end to end.
foreach(case author-path author-crbm author-bad-input)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/author_cases.sh $<TARGET_FILE:motionlab-cli> ${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS cli TIMEOUT 300
                       ENVIRONMENT "MOTIONLAB_DATA_DIR=${MOTIONLAB_SOURCE_DATA_DIR}")
endforeach()

# The physics verbs (report, fix) and generate --physics end to end.
foreach(case physics-report physics-fix physics-generate physics-bad-options)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/physics_cases.sh $<TARGET_FILE:motionlab-cli>
                   ${PROJECT_SOURCE_DIR}/tests/data ${case})
  set_tests_properties(cli.${case} PROPERTIES LABELS cli TIMEOUT 120
                       ENVIRONMENT "MOTIONLAB_DATA_DIR=${MOTIONLAB_SOURCE_DATA_DIR}")
endforeach()
