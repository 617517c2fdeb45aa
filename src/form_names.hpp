// The names of the forms a scheme file may choose, in the order of the integer codes that
// entrain_material_params carries (threshold_form, rate_form, speed_shape, alpha_shape,
// cohesion_rule). The loader parses them and entrain_scheme_material_form reports them from
// here (docs/scheme-format.md, "Version 2 forms"). Not installed.
#pragma once

#include <initializer_list>
#include <string_view>

namespace entrain::detail::form_names {

// Version 2 "threshold.form"; a version 1 file's "shao_lu_2000" law is the first.
inline const std::initializer_list<std::string_view> kThreshold = {
    "jia-wang-eq12", "eq12-cohesion-power", "eq12-diameter-power", "eq12-diameter-powers", "threshold-table"};
// Version 2 "rate.form"; a version 1 file's "shao_2008" law is the first.
inline const std::initializer_list<std::string_view> kRate = {
    "shao-2008-eq13", "eq13-ratio-power", "eq13-threshold-power", "power-table"};
// "distribution" of the take-off speed and of alpha; version 1 allows only the first.
inline const std::initializer_list<std::string_view> kLaunchShape = {"lognormal", "weibull"};
// "cohesion.rule".
inline const std::initializer_list<std::string_view> kCohesionRule = {"F_phi_over_d", "gamma_constant"};

}  // namespace entrain::detail::form_names
