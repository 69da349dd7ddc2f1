rpr_add_test(LAYER data NAME dataset SRCS dataset_test.cpp LINK rpr_data)
rpr_add_test(LAYER data NAME pair_file SRCS pair_file_test.cpp LINK rpr_data)
rpr_add_test(LAYER data NAME pair_mining SRCS pair_mining_test.cpp LINK rpr_data)
