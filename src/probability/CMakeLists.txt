# Chapter "probability": header-only (pdf_conversion.h, probability.h), and its
# demonstration program build/chapters/probability, which runs the chapter's
# chi-square tests with the project's harness (tests/support/chi2.h).
edubpt_chapter_program(probability demo.cpp)
target_include_directories(chapter_probability PRIVATE ${PROJECT_SOURCE_DIR}/tests)
