# Text BPE, state/action bins, vocabulary layout, VLA/WM sequence builders, attention masks.
# Token ids are plain std::vector<int32_t>; nothing here needs tensors yet.
rynn_library(rynn_tokenizers
  SOURCES byte_level.cpp bpe.cpp bins.cpp vocab.cpp image_codes.cpp sequence.cpp mask.cpp
  DEPS rynn_core nlohmann_json::nlohmann_json)
