# Text BPE, state/action bins, vocabulary layout, VLA/WM sequence builders, attention masks.
# Token ids are plain std::vector<int32_t>; nothing here needs tensors yet.
set(RYNN_TOK_SOURCES byte_level.cpp bpe.cpp bins.cpp vocab.cpp image_codes.cpp sequence.cpp mask.cpp)
set(RYNN_TOK_DEPS rynn_core nlohmann_json::nlohmann_json)
if(TARGET rynn_nn)  # the image tokenizer wraps nn's VQ-GAN
  list(APPEND RYNN_TOK_SOURCES vq_image_tokenizer.cpp)
  list(APPEND RYNN_TOK_DEPS rynn_nn)
endif()
rynn_library(rynn_tokenizers SOURCES ${RYNN_TOK_SOURCES} DEPS ${RYNN_TOK_DEPS})
