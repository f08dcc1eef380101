#include "test_util/shard_damage.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>

namespace itraj::test {

uint64_t damage_first_chunk(const std::string& path, const std::string& dataset, uint64_t byte) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << path;
  if (f < 0) return 0;
  const hid_t ds = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  EXPECT_GE(ds, 0) << path << ": " << dataset;
  haddr_t addr = HADDR_UNDEF;
  hsize_t size = 0;
  if (ds >= 0) {
    const hid_t space = H5Dget_space(ds);
    hsize_t offset[2] = {0, 0};
    unsigned mask = 0;
    EXPECT_GE(H5Dget_chunk_info(ds, space, 0, offset, &mask, &addr, &size), 0) << path << ": " << dataset;
    H5Sclose(space);
    H5Dclose(ds);
  }
  H5Fclose(f);
  EXPECT_NE(addr, HADDR_UNDEF) << path << ": " << dataset << " has no stored chunk";
  EXPECT_LT(byte + 4, size) << path << ": " << dataset << ": byte " << byte << " is not among the chunk's " << size
                            << " bytes before its checksum";
  if (addr == HADDR_UNDEF || byte + 4 >= size) return size;
  std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
  const auto at = static_cast<std::streamoff>(addr + byte);
  io.seekg(at);
  char c = 0;
  io.get(c);
  io.seekp(at);
  io.put(static_cast<char>(c ^ 0x10));
  EXPECT_TRUE(io.good()) << path;
  return size;
}

}  // namespace itraj::test
