# Tests of eval/ (world-model metrics). Fixtures: tests/fixtures/eval/, made by
# tests/reference/eval_make_fixtures.py (skimage / scipy / numpy).
# rynn_eval_test(stem label): target eval_<stem>_test from <stem>_test.cpp.
macro(rynn_eval_test stem label)
  rynn_add_test(eval_${stem}_test SOURCES ${stem}_test.cpp LIBS rynn_eval nlohmann_json::nlohmann_json
                LABELS ${label} TIMEOUT 300)
endmacro()

rynn_eval_test(proxy_validation integration)
