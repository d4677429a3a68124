# egonav_add_library(sim ...) — filled in by the module's author
