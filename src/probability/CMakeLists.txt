# Chapter "probability": header-only (pdf_conversion.h, probability.h, and chi2.h,
# the project's one chi-square harness, which the tests use too), and its
# demonstration program build/chapters/probability, which runs the chapter's
# chi-square tests with that harness.
edubpt_chapter_program(probability demo.cpp)
