# Core modules, dependencies pointing down:
# util -> geometry -> video, features -> vo -> motion -> dataset -> sim -> pipeline
foreach(module util geometry video features vo motion dataset sim pipeline)
  add_subdirectory(${module})
endforeach()
