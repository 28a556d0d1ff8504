target_sources(edubpt_lib PRIVATE scene.cpp scene_file.cpp image.cpp film.cpp render_loop.cpp progress.cpp
               memory_budget.cpp stop_signals.cpp)
