#include "export/tensor_file.hpp"

#include <onnx/onnx_pb.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace agv {

Result<Tensor> read_tensor_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status{StatusCode::io_error, "cannot open tensor file '" + path + "'"};
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  if (bytes.size() > (512u << 20)) return Status{StatusCode::out_of_range, path + ": tensor file too large"};
  onnx::TensorProto t;
  if (!t.ParseFromString(bytes)) return Status{StatusCode::parse_error, path + ": not a serialized TensorProto"};
  if (t.data_type() != onnx::TensorProto::FLOAT)
    return Status{StatusCode::unsupported, path + ": data type " + std::to_string(t.data_type()) + " (only float32)"};
  Tensor out;
  out.name = t.name();
  std::int64_t n = 1;
  for (std::int64_t d : t.dims()) {
    if (d < 0 || (d > 0 && n > (std::int64_t{1} << 28) / d)) return Status{StatusCode::out_of_range, path + ": bad dimensions"};
    out.shape.push_back(d);
    n *= d;
  }
  if (t.has_raw_data()) {
    if (t.raw_data().size() != static_cast<std::size_t>(n) * sizeof(float))
      return Status{StatusCode::invalid_argument, path + ": raw data size does not match the shape"};
    out.data.resize(static_cast<std::size_t>(n));
    std::memcpy(out.data.data(), t.raw_data().data(), t.raw_data().size());
  } else {
    if (t.float_data_size() != n) return Status{StatusCode::invalid_argument, path + ": float data does not match the shape"};
    out.data.assign(t.float_data().begin(), t.float_data().end());
  }
  return out;
}

bool all_close(const std::vector<float>& a, const std::vector<float>& b, double rtol, double atol, long* worst) {
  if (worst) *worst = -1;
  if (a.size() != b.size()) return false;
  double worst_excess = 0.0;
  bool ok = true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double excess = std::abs(static_cast<double>(a[i]) - b[i]) - (atol + rtol * std::abs(static_cast<double>(b[i])));
    if (excess > 0 || std::isnan(a[i]) != std::isnan(b[i])) {
      ok = false;
      if (worst && (excess > worst_excess || *worst < 0)) worst_excess = excess, *worst = static_cast<long>(i);
    }
  }
  return ok;
}

}  // namespace agv
