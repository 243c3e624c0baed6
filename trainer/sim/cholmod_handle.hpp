#pragma once
// RAII ownership of CHOLMOD objects: the common workspace and the objects
// allocated from it are freed in reverse order, on every exit path.
#include <suitesparse/cholmod.h>

#include <memory>

namespace agv::sim {

class CholmodCommon {
 public:
  CholmodCommon() { cholmod_start(&c_); c_.print = 0; }
  ~CholmodCommon() { cholmod_finish(&c_); }
  CholmodCommon(const CholmodCommon&) = delete;
  CholmodCommon& operator=(const CholmodCommon&) = delete;
  cholmod_common* get() { return &c_; }

 private:
  cholmod_common c_;
};

// Deleters bound to the common they were allocated from.
struct CholmodFree {
  cholmod_common* common;
  void operator()(cholmod_triplet* p) const { cholmod_free_triplet(&p, common); }
  void operator()(cholmod_sparse* p) const { cholmod_free_sparse(&p, common); }
  void operator()(cholmod_factor* p) const { cholmod_free_factor(&p, common); }
  void operator()(cholmod_dense* p) const { cholmod_free_dense(&p, common); }
};
template <typename T>
using CholmodPtr = std::unique_ptr<T, CholmodFree>;

}  // namespace agv::sim
