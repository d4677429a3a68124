# egonav_add_library(pipeline ...) — filled in by the module's author
