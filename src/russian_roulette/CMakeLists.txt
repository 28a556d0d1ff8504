# Chapter "Russian roulette": header-only estimator, and its demonstration
# program build/chapters/russian_roulette.
edubpt_chapter_program(russian_roulette demo.cpp)
