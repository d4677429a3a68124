# egonav_add_library(dataset ...) — filled in by the module's author
