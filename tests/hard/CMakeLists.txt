# Hard cases: the generated malformed-scene corpus and the child-process runner, used
# by the engine tests, and wetcloth_corpus, which writes the corpus out (the fuzzers' seeds).
# Included from tests/ and from tests/fuzz/, whichever comes first.
add_library(wetcloth_hard_corpus STATIC corpus.cpp spawn.cpp)
target_link_libraries(wetcloth_hard_corpus PUBLIC wetcloth_options)
add_executable(wetcloth_corpus corpus_main.cpp)
target_link_libraries(wetcloth_corpus PRIVATE wetcloth_hard_corpus)
