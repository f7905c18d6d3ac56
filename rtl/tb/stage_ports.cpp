// What the stage co-simulations share (rtl/tb/stage_ports.hpp): the model's front stages for a
// pixel, and the LOD's side of the co-simulations that end in the LOD stage.
#include "stage_ports.hpp"

#include <stdexcept>

namespace texsim::rtl {

void throw_on_error(texsim_status s) {
    if (s != TEXSIM_OK) throw std::runtime_error(texsim_last_error());
}

ModelFront model_front(texsim_model* model, int object, texsim_binding binding, int x, int y) {
    texsim_numerators num{};
    ModelFront f{};
    throw_on_error(texsim_numerators_at(model, object, binding, x, y, &num));
    throw_on_error(texsim_perspective(model, object, binding, &num, &f.persp));
    throw_on_error(
        texsim_lod(model, object, binding, f.persp.w_mant_raw, f.persp.w_exp, x, y, &f.lod));
    return f;
}

std::vector<trace::FieldSpec> lod_fields() {
    using trace::FieldSpec;
    return {FieldSpec{"lambda", 5, 8, true}, FieldSpec{"fine", 4, 0, false},
            FieldSpec{"coarse", 4, 0, false}, FieldSpec{"gamma", 0, 8, false},
            FieldSpec{"flags", 4, 0, false}};
}

std::vector<std::string> lod_tallies() {
    return {"without W", "magnified", "clamped", "blended"};
}

unsigned lod_expected(texsim_model* model, int object, texsim_binding binding, std::int64_t w_mant,
                      std::int32_t w_exp, int x, int y, std::int64_t* f) {
    texsim_lod_out want{};
    if (texsim_lod(model, object, binding, w_mant, w_exp, x, y, &want) != TEXSIM_OK)
        throw std::runtime_error(texsim_last_error());
    f[0] = want.lambda_raw;
    f[1] = want.fine;
    f[2] = want.coarse;
    f[3] = want.gamma_raw;
    f[4] = want.flags;
    return ((want.flags & 8) != 0 ? 1u : 0u) | ((want.flags & 1) != 0 ? 2u : 0u) |
           ((want.flags & 6) != 0 ? 4u : 0u) | (want.gamma_raw != 0 ? 8u : 0u);
}

} // namespace texsim::rtl
