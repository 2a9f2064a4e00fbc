#include "isim/flight/policy_trace.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace isim::flight {

namespace {

// Euler yaw rate from body rates: psi_dot = (q sin(phi) + r cos(phi)) / cos(theta).
double YawRate(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& w_B) {
  const Eigen::Matrix3d R = q_WB.toRotationMatrix();
  const double phi = std::atan2(R(2, 1), R(2, 2));
  const double theta = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double c = std::cos(theta);
  return std::abs(c) > 1e-6 ? (w_B.y() * std::sin(phi) + w_B.z() * std::cos(phi)) / c : 0.0;
}

}  // namespace

std::string PolicyTraceCsv(const PolicyTrace& trace, bool coasted_column) {
  std::string out =
      "t_s,target_valid,p_bar_x,p_bar_y,p_x_px,p_y_px,box_w_px,box_h_px,"
      "cmd_v_x_mps,cmd_v_y_mps,cmd_v_z_mps,cmd_yaw_rate_radps,v_x_mps,v_y_mps,v_z_mps,yaw_rate_radps,"
      "p_n_m,p_e_m,p_d_m,target_n_m,target_e_m,target_d_m,speed_mps,distance_m,c_z_true_m";
  out += coasted_column ? ",target_coasted\n" : "\n";
  out.reserve(out.size() + trace.size() * 260);
  char buf[40];
  auto num = [&](double v, char end = ',') {
    // %.9g text (std::to_chars with a precision formats as printf does, several times faster).
    char* p = std::to_chars(buf, buf + sizeof buf - 1, std::isfinite(v) ? v : 0.0, std::chars_format::general, 9).ptr;
    *p++ = end;
    out.append(buf, p);
  };
  for (const auto& e : trace) {
    const auto& o = e.obs;
    num(o.t_s);
    num(o.target_valid ? 1 : 0);
    num(o.p_bar.x()), num(o.p_bar.y()), num(o.p_px.x()), num(o.p_px.y());
    num(o.box_size_px.x()), num(o.box_size_px.y());
    for (int i = 0; i < 3; ++i) num(e.act.v_G_mps[i]);
    num(e.act.yaw_rate_radps);
    for (int i = 0; i < 3; ++i) num(o.v_G_mps[i]);
    num(YawRate(o.q_WB, o.w_B_radps));
    for (int i = 0; i < 3; ++i) num(e.p_W_m[i]);
    for (int i = 0; i < 3; ++i) num(e.target_W_m[i]);
    num(o.v_W_mps.norm());
    num((e.target_W_m - e.p_W_m).norm());
    num(e.c_z_true_m, coasted_column ? ',' : '\n');
    if (coasted_column) out += e.coasted ? "1\n" : "0\n";
  }
  return out;
}

}  // namespace isim::flight
