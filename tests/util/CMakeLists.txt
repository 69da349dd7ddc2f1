rpr_add_test(LAYER util NAME text SRCS text_test.cpp LINK rpr_util)
rpr_add_test(LAYER util NAME files SRCS files_test.cpp LINK rpr_util)
rpr_add_test(LAYER util NAME run_lock SRCS run_lock_test.cpp LINK rpr_util)
rpr_add_test(LAYER util NAME allocator SRCS allocator_test.cpp LINK rpr_util)
