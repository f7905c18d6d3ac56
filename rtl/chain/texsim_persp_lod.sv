/* verilator lint_off UNUSEDSIGNAL */ // the perspective outputs the LOD does not take (u, v, …)
// The perspective and LOD stages chained (docs/rtl.md): texsim_perspective → a texsim_fifo of
// FIFO_DEPTH entries (timing.fifo_depth, as the timing model's FIFO between the two stages)
// → texsim_lod, valid/ready throughout. The FIFO carries W (w_mant, w_exp); the LOD's pixel
// (x, y), which only its exact-D term reads, comes from a raster counter at the FIFO's output:
// a lookup's pixels pass in scanline order, as the timing model's sequence numbers (the
// counter starts at (0, 0) on reset and wraps at setup_width). Parameters: both stages' (one
// MUL_LATENCY), the FIFO's depth, and the LOD's planted faults (the co-simulation's own test).
module texsim_persp_lod #(
    parameter int COEF_BITS = 32,
    parameter int SEED_INDEX_BITS = 7,
    parameter int SEED_BITS = 10,
    parameter int NEWTON_STEPS = 2,
    parameter int RECIP_FRAC_BITS = 32,
    parameter int UV_FRAC_BITS = 8,
    parameter int LOG2_TABLE_BITS = 6,
    parameter int LOG2_INTERPOLATE = 1,
    parameter int LOG2_FRAC_BITS = 12,
    parameter int LAMBDA_FRAC_BITS = 8,
    parameter int EXACT_DISTANCE = 0,
    parameter int MUL_LATENCY = 3,
    parameter int FIFO_DEPTH = 4,
    parameter int XY_BITS = 16,
    parameter SEED_ROM = "perspective_seeds.hex",
    parameter LOG2_ROM = "lod_log2.hex",
    parameter int PLANT_BIT = -1,               // the LOD's (a bit of W's ROM entry)
    parameter int PLANT_NO_OUTPUT_REGISTER = 0  // the LOD's
) (
    input logic clk,
    input logic rst_n,
    // The perspective stage's plane (texsim_perspective_setup).
    input logic signed [COEF_BITS-1:0] plane_a_u, plane_b_u, plane_c_u,
    input logic signed [COEF_BITS-1:0] plane_a_v, plane_b_v, plane_c_v,
    input logic signed [COEF_BITS-1:0] plane_a_w, plane_b_w, plane_c_w,
    input logic signed [15:0] plane_exp_u, plane_exp_v, plane_exp_w, plane_scale_exp,
    // The LOD's constants (texsim_lod_setup).
    input logic signed [23:0] setup_k_plane,
    input logic signed [12:0] setup_bias, setup_min_lod, setup_max_lod,
    input logic [47:0] setup_inv_focal2, setup_inv_focal2_x,
    input logic [XY_BITS-1:0] setup_width, setup_height,
    input logic setup_trilinear,
    input logic [3:0] setup_last_level,
    // Pixels in (the perspective stage's input), LodOut out (the LOD's output).
    input logic in_valid,
    output logic in_ready,
    input logic [XY_BITS-1:0] in_x, in_y,
    output logic out_valid,
    input logic out_ready,
    output logic signed [12:0] out_lambda,
    output logic [3:0] out_fine, out_coarse,
    output logic [7:0] out_gamma,
    output logic [3:0] out_flags
);
    // Perspective → FIFO.
    logic p_valid, p_ready;
    logic signed [23:0] p_u, p_v;
    logic [39:0] p_w_mant;
    logic signed [31:0] p_w_exp;
    logic [41:0] p_recip;
    logic [2:0] p_flags;
    texsim_perspective #(
        .COEF_BITS(COEF_BITS), .SEED_INDEX_BITS(SEED_INDEX_BITS), .SEED_BITS(SEED_BITS),
        .NEWTON_STEPS(NEWTON_STEPS), .RECIP_FRAC_BITS(RECIP_FRAC_BITS),
        .UV_FRAC_BITS(UV_FRAC_BITS), .MUL_LATENCY(MUL_LATENCY), .XY_BITS(XY_BITS),
        .SEED_ROM(SEED_ROM)
    ) perspective (
        .clk, .rst_n, .plane_a_u, .plane_b_u, .plane_c_u, .plane_a_v, .plane_b_v, .plane_c_v,
        .plane_a_w, .plane_b_w, .plane_c_w, .plane_exp_u, .plane_exp_v, .plane_exp_w,
        .plane_scale_exp, .in_valid, .in_ready, .in_x, .in_y, .out_valid(p_valid),
        .out_ready(p_ready), .out_u(p_u), .out_v(p_v), .out_w_mant(p_w_mant),
        .out_w_exp(p_w_exp), .out_recip(p_recip), .out_flags(p_flags)
    );
    // FIFO → LOD.
    logic l_valid, l_ready;
    logic [71:0] l_w;
    texsim_fifo #(
        .DEPTH(FIFO_DEPTH),
        .WIDTH(72)
    ) fifo (
        .clk, .rst_n, .in_valid(p_valid), .in_ready(p_ready), .in_data({p_w_exp, p_w_mant}),
        .out_valid(l_valid), .out_ready(l_ready), .out_data(l_w)
    );
    // The raster position of the pixel at the FIFO's head.
    logic [XY_BITS-1:0] x, y;
    always_ff @(posedge clk)
        if (!rst_n) begin
            x <= '0;
            y <= '0;
        end else if (l_valid && l_ready) begin
            x <= x == setup_width - 1'b1 ? '0 : x + 1'b1;
            y <= x == setup_width - 1'b1 ? y + 1'b1 : y;
        end
    texsim_lod #(
        .LOG2_TABLE_BITS(LOG2_TABLE_BITS), .LOG2_INTERPOLATE(LOG2_INTERPOLATE),
        .LOG2_FRAC_BITS(LOG2_FRAC_BITS), .LAMBDA_FRAC_BITS(LAMBDA_FRAC_BITS),
        .EXACT_DISTANCE(EXACT_DISTANCE), .MUL_LATENCY(MUL_LATENCY), .XY_BITS(XY_BITS),
        .LOG2_ROM(LOG2_ROM), .PLANT_BIT(PLANT_BIT),
        .PLANT_NO_OUTPUT_REGISTER(PLANT_NO_OUTPUT_REGISTER)
    ) lod (
        .clk, .rst_n, .setup_k_plane, .setup_bias, .setup_min_lod, .setup_max_lod,
        .setup_inv_focal2, .setup_inv_focal2_x, .setup_width, .setup_height, .setup_trilinear,
        .setup_last_level, .in_valid(l_valid), .in_ready(l_ready), .in_x(x), .in_y(y),
        .in_w_mant(l_w[39:0]), .in_w_exp(l_w[71:40]), .out_valid, .out_ready, .out_lambda,
        .out_fine, .out_coarse, .out_gamma, .out_flags
    );
endmodule
