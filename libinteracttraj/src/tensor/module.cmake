# Window -> tensors: lane segments, codes and targets (sample.h, torch-free types), padded
# batches (batch.h) and the shuffled multi-shard loader (loader.h). The first layer below the
# torch line and the only one that converts scenes into model inputs.
itraj_add_module(tensor DEPS interacttraj::codes interacttraj::io ${TORCH_LIBRARIES})
