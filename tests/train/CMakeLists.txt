rynn_add_test(train_config_tests SOURCES config_io_test.cpp LIBS rynn_train LABELS unit)
if(TARGET rynn_data AND TARGET rynn_tokenizers)
  rynn_add_test(train_sampler_tests SOURCES sampler_test.cpp LIBS rynn_data rynn_tokenizers LABELS unit)
endif()
