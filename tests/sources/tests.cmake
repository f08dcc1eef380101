itraj_add_test(sources DEPS interacttraj::sources LABELS data)

# The small SUMO corpus, end to end (real SUMO): exit 77 = skipped when SUMO is absent.
if(TARGET sumo-corpus)
  add_test(NAME sources.sumo_small_corpus
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/sumo_corpus_test.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:sumo-corpus> ${PROJECT_BINARY_DIR}/Testing/tmp/sumo-small-corpus)
  set_tests_properties(sources.sumo_small_corpus PROPERTIES LABELS "sumo" SKIP_RETURN_CODE 77
                       TIMEOUT 600 ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
endif()
