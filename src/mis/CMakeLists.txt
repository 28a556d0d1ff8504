# Chapter "MIS": header-only (mis.h, the weights the BDPT uses; lobe_and_light.h,
# the chapter's integrand), and its demonstration program build/chapters/mis.
edubpt_chapter_program(mis demo.cpp)
