# Tests of eval/ (world-model metrics). Fixtures: tests/fixtures/eval/, made by
# tests/reference/eval_make_fixtures.py (skimage / scipy / numpy).
# rynn_eval_test(stem label): target eval_<stem>_test from <stem>_test.cpp.
macro(rynn_eval_test stem label)
  rynn_add_test(eval_${stem}_test SOURCES ${stem}_test.cpp LIBS rynn_eval nlohmann_json::nlohmann_json
                LABELS ${label} TIMEOUT 300)
endmacro()

rynn_eval_test(proxy_validation integration)
rynn_eval_test(reference reference)
rynn_eval_test(npy unit)
rynn_eval_test(metrics unit)
rynn_eval_test(cli integration)

# The CLI test runs the rynn executable: build it first and point RYNN_BIN at it (the default in
# cmake/rynn.cmake, <test dir>/../apps/rynn, is build/tests/apps/rynn for tests in tests/eval/).
if(TARGET rynn)
  add_dependencies(eval_cli_test rynn)
  set_property(TEST eval_cli_test APPEND PROPERTY ENVIRONMENT "RYNN_BIN=$<TARGET_FILE:rynn>")
endif()

# Closed-loop harness, world-model harness and reports (they need sim/ for the rollouts).
if(TARGET rynn_sim)
  rynn_eval_test(rollout integration)
  rynn_eval_test(report unit)
endif()
rynn_eval_test(wm_eval unit)
