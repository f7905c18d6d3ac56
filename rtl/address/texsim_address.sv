/* verilator lint_off UNUSEDSIGNAL */ // bits a later rank or a layout no longer reads
/* verilator lint_off DECLFILENAME */ // the stage's two level datapaths beside its top
// The texture address stage of the planar texture unit (docs/stage_address.md, SPEC §4.3) in
// synthesizable SystemVerilog: from u, v (s16.8 level-0 texels) and the LOD's fine and coarse
// levels and γ, per level used the footprint s = u·2^−L − 0.5, i0 = ⌊s⌋, i1 = i0 + 1 (NEAREST:
// ⌊u·2^−L⌋, i1 = i0) through the wrap modes, α, β (the top SUBTEXEL_BITS of the fraction), the
// paper's four numbers (block, local, weight, drop) and the four texel byte addresses in the
// layout LAYOUT (default the Fig. 3 mip-pair address), and the border mask. The model's bits
// are the specification (src/address/footprint-inl.h, layout-inl.h, AddressUnit::complete);
// rtl/tb/address_cosim.cpp checks every output bit and every handshake cycle against it.
//
// Two level datapaths side by side, as AddressUnit::compute: the fine level (lod.fine, region
// = fine) and, for a trilinear binding, the coarse one (lod.coarse, region = the fine level; a
// coarse level below its region is split 2-bit and addressed as the region's coarse parents).
// One- level filters leave the coarse outputs 0, as the model.
//
// Timing (sim/timing/stage_timing.cpp): LATENCY = timing.address_latency cycles (≥ 2: the
// shared handshake needs a rank), initiation interval 1, one pixel (both levels) a cycle, as
// the timing model's address stage: the cycle a pixel is accepted computes both footprints
// (s, floor, fraction, weights, the level sizes and the wraps; the true modulus of a
// non-power-of-two repeat or mirror by an 18-step restoring division, combinational), LATENCY
// − 2 ranks carry them, and the last cycle's split, layout (the row-pitch multiplies) and border
// mask drive out_* combinationally. The handshake is rtl/common/texsim_pipe_control.sv.
//
// The binding's constants (setup_*: texsim_address_setup) are held stable while its pixels are
// in flight. A block-compressed (dds) texture (setup_compressed) is split in its block grid,
// offset by (du, dv) >> L, and addressed by its 4 × 4 blocks as the DDS stores them
// (compressed_block_offset in texsim/address.hpp).
// A level's side max(1, size >> L), as every mip chain is built (the model's mip_sizes).
function automatic logic [15:0] texsim_level_size(input logic [15:0] size, input logic [3:0] level);
    texsim_level_size = size >> level == '0 ? 16'd1 : size >> level;
endfunction

module texsim_address_footprint #(
    parameter int SUBTEXEL_BITS = 8
) (
    input logic signed [23:0] u, v,         // s16.8
    input logic [3:0] level_in,             // the LOD's level (clamped here to the chain)
    input logic [15:0] width, height,       // level 0's size
    input logic [1:0] wrap_s, wrap_t,       // 0 repeat, 1 mirrored, 2 clamp to edge, 3 border
    input logic masked_s, masked_t,         // repeat of a power-of-two size: by a mask
    input logic nearest,
    input logic [3:0] last_level,
    output logic [3:0] level,
    output logic signed [15:0] i0, i1, j0, j1, // wrapped; −1 = border
    output logic [7:0] alpha, beta,         // u0.8
    output logic [21:0] frac_u, frac_v      // frac(s) with 8 + L bits
);
    // (i mod n) ≥ 0 for |i| < 2^17, 1 ≤ n < 2^17: restoring division of |i|, then n − r for a
    // negative i (the model's mod_positive, src/lanes/wide-inl.h).
    function automatic logic [16:0] mod_positive(input logic signed [17:0] i, input logic [16:0] n);
        logic [17:0] r;
        logic [35:0] nk;
        r = i < 0 ? 18'(-i) : 18'(i);
        for (int k = 17; k >= 0; k--) begin
            nk = 36'(n) << k;
            if (nk[35:18] == '0 && r >= nk[17:0]) r = r - nk[17:0];
        end
        if (i < 0 && r != '0) r = 18'(n) - r;
        mod_positive = r[16:0];
    endfunction

    // An index x through an axis's wrap mode (Vulkan's formulas, footprint-inl.h's wrap_lanes),
    // m = x mod n its modulus (n = size, or 2·size mirrored); size ≥ 1.
    function automatic logic signed [15:0] wrap_one(input logic signed [17:0] x,
                                                    input logic [16:0] m, input logic [15:0] size,
                                                    input logic [1:0] mode, input logic masked);
        logic signed [17:0] s, d, mirror, w;
        s = 18'(size);
        case (mode)
            2'd0: w = masked ? (x & (s - 18'sd1)) : 18'(m);
            2'd1: begin
                d = 18'(m) - s;
                mirror = d < 0 ? -18'sd1 - d : d;
                w = s - 18'sd1 - mirror;
            end
            2'd2: w = x < 0 ? 18'sd0 : x > s - 18'sd1 ? s - 18'sd1 : x;
            default: w = x < 0 || x >= s ? -18'sd1 : x;
        endcase
        wrap_one = w[15:0];
    endfunction

    // i0 and i1 = i0 + step of one axis, {i1, i0}: i1's modulus is i0's plus one, wrapped once.
    function automatic logic [31:0] wrap_pair(input logic signed [17:0] i, input logic step,
                                              input logic [15:0] size, input logic [1:0] mode,
                                              input logic masked);
        logic [16:0] n, m0, m1;
        n = mode == 2'd1 ? {size, 1'b0} : {1'b0, size};
        m0 = mod_positive(i, n);
        m1 = m0 + 17'(step) == n ? '0 : m0 + 17'(step);
        wrap_pair = {wrap_one(i + 18'(step), m1, size, mode, masked),
                     wrap_one(i, m0, size, mode, masked)};
    endfunction

    logic [4:0] fb;                          // fraction bits of s: 8 + L
    logic signed [24:0] half, su, sv, first_u, first_v;
    logic [21:0] frac_mask;
    logic [15:0] size_s, size_t;
    logic step;
    always_comb begin
        level = level_in > last_level ? last_level : level_in;
        fb = 5'd8 + {1'b0, level};
        // u·2^−L is u's raw integer read with 8 + L fraction bits; −0.5 is 2^(fb − 1).
        half = nearest ? '0 : 25'sd1 <<< (fb - 5'd1);
        su = 25'(u) - half;
        sv = 25'(v) - half;
        first_u = su >>> fb;
        first_v = sv >>> fb;
        frac_mask = 22'((23'd1 << fb) - 23'd1);
        frac_u = 22'(su) & frac_mask;
        frac_v = 22'(sv) & frac_mask;
        alpha = nearest ? '0 : 8'((frac_u >> (fb - 5'(SUBTEXEL_BITS))) << (8 - SUBTEXEL_BITS));
        beta = nearest ? '0 : 8'((frac_v >> (fb - 5'(SUBTEXEL_BITS))) << (8 - SUBTEXEL_BITS));
        // The level's size max(1, size >> L).
        size_s = texsim_level_size(width, level);
        size_t = texsim_level_size(height, level);
        step = !nearest;
        {i1, i0} = wrap_pair(18'(first_u), step, size_s, wrap_s, masked_s);
        {j1, j0} = wrap_pair(18'(first_v), step, size_t, wrap_t, masked_t);
    end
endmodule

// One level's split, texel addresses and border mask from its footprint (AddressUnit::complete
// and layout-inl.h's address_lanes): `region` is the lookup's fine level.
module texsim_address_layout #(
    parameter int SUBTEXEL_BITS = 8,
    parameter int LAYOUT = 2                 // address.layout: 0 row_major, 1 tiled, 2 mip_pair
) (
    input logic [3:0] level, region,
    input logic signed [15:0] i0, i1, j0, j1,
    input logic [21:0] frac_u, frac_v,
    input logic nearest,
    input logic [15*32-1:0] region_base, row_pitch, // per region, 32 bits each
    // A compressed chain: its block grid and blocks (texsim_address_setup).
    input logic compressed,
    input logic [15:0] width, height,       // level 0's size
    input logic [1:0] grid_du, grid_dv,     // level 0's block-grid offset
    input logic block16,                    // 16-byte blocks (BC3); 0: 8-byte (BC1)
    input logic [15*32-1:0] block_base,     // per level, its first block's byte
    output logic signed [15:0] block_u, block_v,
    output logic [2:0] local_u, local_v,
    output logic [21:0] drop_u, drop_v,
    output logic [4*32-1:0] addr,           // texel k at bits 32k … 32k + 31
    output logic [3:0] border
);
    // Bits 0 … 4 of x at bits 0, 2, 4, 6, 8 (a block's texel interleave).
    function automatic logic [31:0] spread(input logic [4:0] x);
        spread = '0;
        for (int b = 0; b < 5; b++) spread[2*b] = x[b];
    endfunction

    // A border texel's index (−1) addresses texel 0 (its address is 0 below).
    function automatic logic [31:0] index(input logic signed [15:0] i);
        index = i < 0 ? '0 : {16'd0, i};
    endfunction
    // The column part of texel index i, the row part of j (layout-inl.h): mip_pair's `coarse`
    // addresses a coarse parent in the region's coarse part.
    function automatic logic [31:0] column_part(input logic [31:0] i, input logic coarse);
        logic [31:0] b, l;
        if (LAYOUT == 0) column_part = i << 2;
        else if (LAYOUT == 1) column_part = ((i >> 5) << 12) + (spread(5'(i)) << 2);
        else begin
            b = coarse ? i >> 2 : i >> 3;
            l = i & (coarse ? 32'd3 : 32'd7);
            column_part = (b << 8) + (b << 6) + (coarse ? 32'd256 : 32'd0) + (spread(5'(l)) << 2);
        end
    endfunction
    function automatic logic [31:0] row_part(input logic [31:0] j, input logic coarse,
                                             input logic [31:0] pitch);
        logic [31:0] b, l;
        if (LAYOUT == 0) row_part = j * pitch;
        else if (LAYOUT == 1) row_part = (j >> 5) * pitch + (spread(5'(j)) << 3);
        else begin
            b = coarse ? j >> 2 : j >> 3;
            l = j & (coarse ? 32'd3 : 32'd7);
            row_part = b * pitch + (spread(5'(l)) << 3);
        end
    endfunction

    // A compressed level's stored index of texel i (0 … size − 1) on an axis offset by d: i − d,
    // below 0 only for the first d ≤ 3 texels, there taken mod size (three adds of size reach
    // 0 … size − 1 for any size ≥ 1).
    function automatic logic [15:0] stored(input logic signed [15:0] i, input logic [1:0] d,
                                           input logic [15:0] size);
        logic signed [17:0] t;
        t = 18'(i) - 18'(d);
        for (int k = 0; k < 3; k++) if (t < 0) t = t + 18'(size);
        stored = t[15:0];
    endfunction
    // A compressed level's block row part and column part of texel (i, j) (blocks row-major,
    // ⌈w/4⌉ a row; a side ≤ 16384 texels, so a block row or column < 2^12 and a row's blocks
    // ≤ 2^12): the block's index is their sum.
    function automatic logic [24:0] block_row(input logic signed [15:0] j, input logic [1:0] dv,
                                              input logic [15:0] h, input logic [12:0] row_blocks);
        logic [11:0] r;
        r = 12'(stored(j, dv, h) >> 2);
        block_row = 25'(r) * 25'(row_blocks);
    endfunction
    function automatic logic [11:0] block_column(input logic signed [15:0] i, input logic [1:0] du,
                                                 input logic [15:0] w);
        block_column = 12'(stored(i, du, w) >> 2);
    endfunction

    // A block index's byte offset.
    function automatic logic [31:0] block_bytes(input logic [31:0] b, input logic wide);
        block_bytes = wide ? b << 4 : b << 3;
    endfunction

    logic split_fine, coarse;
    logic [3:0] p;                           // the region the addresses are in
    logic [31:0] base, pitch, col0, col1, row0, row1;
    logic [4:0] drop_bits;
    logic [21:0] drop_mask;
    logic [1:0] du, dv;                      // the level's block-grid offset (0 uncompressed)
    logic signed [15:0] gi, gj;              // i0 − du, j0 − dv
    logic [15:0] w, h;                       // the level's size
    logic [12:0] row_blocks;                 // ⌈w/4⌉
    logic [24:0] brow0, brow1;               // block rows of j0, j1 times row_blocks
    logic [11:0] bcol0, bcol1;               // block columns of i0, i1
    logic [31:0] first_block;
    always_comb begin
        // The four numbers of the wrapped i0 (j0) in the level's block grid: a level is split as
        // its lookup's fine level (8×8 blocks) or as the coarse parent below it (4×4).
        split_fine = level == region;
        du = compressed ? grid_du >> level : '0;
        dv = compressed ? grid_dv >> level : '0;
        gi = i0 - 16'(du);
        gj = j0 - 16'(dv);
        block_u = split_fine ? gi >>> 3 : gi >>> 2;
        block_v = split_fine ? gj >>> 3 : gj >>> 2;
        local_u = 3'(gi) & (split_fine ? 3'd7 : 3'd3);
        local_v = 3'(gj) & (split_fine ? 3'd7 : 3'd3);
        drop_bits = 5'd8 + {1'b0, level} - (nearest ? 5'd0 : 5'(SUBTEXEL_BITS));
        drop_mask = nearest ? '1 : 22'((23'd1 << drop_bits) - 23'd1);
        drop_u = frac_u & drop_mask;
        drop_v = frac_v & drop_mask;
        // Only mip_pair keeps a coarse level beside the fine one; the others address every
        // level in its own region.
        p = LAYOUT == 2 ? region : level;
        coarse = level != p;
        base = region_base[32*p+:32];
        pitch = row_pitch[32*p+:32];
        col0 = column_part(index(i0), coarse);
        col1 = column_part(index(i1), coarse);
        row0 = base + row_part(index(j0), coarse, pitch);
        row1 = base + row_part(index(j1), coarse, pitch);
        border = {i1 < 0 || j1 < 0, i0 < 0 || j1 < 0, i1 < 0 || j0 < 0, i0 < 0 || j0 < 0};
        addr[0+:32] = border[0] ? '0 : col0 + row0;
        addr[32+:32] = border[1] ? '0 : col1 + row0;
        addr[64+:32] = border[2] ? '0 : col0 + row1;
        addr[96+:32] = border[3] ? '0 : col1 + row1;
        if (compressed) begin
            w = texsim_level_size(width, level);
            h = texsim_level_size(height, level);
            row_blocks = 13'((17'(w) + 17'd3) >> 2);
            brow0 = block_row(j0, dv, h, row_blocks);
            brow1 = block_row(j1, dv, h, row_blocks);
            bcol0 = block_column(i0, du, w);
            bcol1 = block_column(i1, du, w);
            first_block = block_base[32*level+:32];
            addr[0+:32] = border[0] ? '0 : first_block + block_bytes(32'(brow0) + 32'(bcol0), block16);
            addr[32+:32] = border[1] ? '0 : first_block + block_bytes(32'(brow0) + 32'(bcol1), block16);
            addr[64+:32] = border[2] ? '0 : first_block + block_bytes(32'(brow1) + 32'(bcol0), block16);
            addr[96+:32] = border[3] ? '0 : first_block + block_bytes(32'(brow1) + 32'(bcol1), block16);
        end else begin
            w = '0;
            h = '0;
            row_blocks = '0;
            brow0 = '0;
            brow1 = '0;
            bcol0 = '0;
            bcol1 = '0;
            first_block = '0;
        end
    end
endmodule

module texsim_address #(
    parameter int SUBTEXEL_BITS = 8,         // address.subtexel_bits (α, β; the drop's width)
    parameter int LAYOUT = 2,                // address.layout (0 row_major, 1 tiled, 2 mip_pair)
    parameter int ADDRESS_LATENCY = 2,       // timing.address_latency (≥ 2)
    // A planted fault for the co-simulation's own test (docs/rtl.md): ≥ 0 inverts that bit of
    // the fine level's wrapped i0 as the ranks carry it. −1 (the design) plants nothing.
    parameter int PLANT_BIT = -1,
    // A planted handshake fault: 1 leaves the output register out. 0: the design.
    parameter int PLANT_NO_OUTPUT_REGISTER = 0
) (
    input logic clk,
    input logic rst_n,
    // The binding's address constants (texsim_address_setup).
    input logic [15:0] setup_width, setup_height,  // level 0's size, 1 … 16384
    input logic [1:0] setup_wrap_s, setup_wrap_t,
    input logic setup_masked_s, setup_masked_t,
    input logic [1:0] setup_filter,                // 0 nearest, 1 bilinear, 2 trilinear
    input logic [3:0] setup_last_level,            // levels − 1
    input logic [15*32-1:0] setup_region_base, setup_row_pitch, // region r: bits 32r … 32r+31
    input logic setup_compressed,                  // a block-compressed chain
    input logic [1:0] setup_grid_du, setup_grid_dv, // its block-grid offset at level 0
    input logic setup_block16,                     // its blocks are 16 bytes (BC3), else 8 (BC1)
    input logic [15*32-1:0] setup_block_base,      // level l: bits 32l … 32l+31
    // Pixels in: u, v from the perspective stage, the LOD's levels and γ.
    input logic in_valid,
    output logic in_ready,
    input logic signed [23:0] in_u, in_v,          // s16.8
    input logic [3:0] in_fine, in_coarse,
    input logic [7:0] in_gamma,                    // u0.8
    // AddressOut (include/texsim/address.hpp): fine level f, coarse level c.
    output logic out_valid,
    input logic out_ready,
    output logic [3:0] out_f_level, out_c_level,
    output logic signed [15:0] out_f_i0, out_f_i1, out_f_j0, out_f_j1,
    output logic signed [15:0] out_c_i0, out_c_i1, out_c_j0, out_c_j1,
    output logic [7:0] out_f_alpha, out_f_beta, out_c_alpha, out_c_beta,
    output logic signed [15:0] out_f_block_u, out_f_block_v, out_c_block_u, out_c_block_v,
    output logic [2:0] out_f_local_u, out_f_local_v, out_c_local_u, out_c_local_v,
    output logic [21:0] out_f_drop_u, out_f_drop_v, out_c_drop_u, out_c_drop_v,
    output logic [31:0] out_f_addr0, out_f_addr1, out_f_addr2, out_f_addr3,
    output logic [31:0] out_c_addr0, out_c_addr1, out_c_addr2, out_c_addr3,
    output logic [3:0] out_f_border, out_c_border,
    output logic out_two_levels
);
    localparam int RANKS = ADDRESS_LATENCY - 1;
    // One level's footprint as the ranks carry it.
    localparam int FP = 4 + 4 * 16 + 2 * 8 + 2 * 22;
    localparam int P = 2 * FP + 1;           // both levels and two_levels
    localparam logic [15:0] PLANT_MASK =
        PLANT_BIT >= 0 ? 16'(1) << (PLANT_BIT >= 0 ? PLANT_BIT : 0) : '0;
    if (ADDRESS_LATENCY < 2) begin : latency_check
        $error("texsim_address: ADDRESS_LATENCY must be at least 2");
    end

    wire nearest = setup_filter == 2'd0;
    wire trilinear = setup_filter == 2'd2;

    // --- Cycle 0: both footprints --------------------------------------------------------------
    logic [3:0] f_level, c_level;
    logic signed [15:0] f_i0, f_i1, f_j0, f_j1, c_i0, c_i1, c_j0, c_j1;
    logic [7:0] f_alpha, f_beta, c_alpha, c_beta;
    logic [21:0] f_frac_u, f_frac_v, c_frac_u, c_frac_v;
    texsim_address_footprint #(.SUBTEXEL_BITS(SUBTEXEL_BITS)) fine_footprint (
        .u(in_u), .v(in_v), .level_in(in_fine), .width(setup_width), .height(setup_height),
        .wrap_s(setup_wrap_s), .wrap_t(setup_wrap_t), .masked_s(setup_masked_s),
        .masked_t(setup_masked_t), .nearest, .last_level(setup_last_level),
        .level(f_level), .i0(f_i0), .i1(f_i1), .j0(f_j0), .j1(f_j1), .alpha(f_alpha),
        .beta(f_beta), .frac_u(f_frac_u), .frac_v(f_frac_v));
    texsim_address_footprint #(.SUBTEXEL_BITS(SUBTEXEL_BITS)) coarse_footprint (
        .u(in_u), .v(in_v), .level_in(in_coarse), .width(setup_width), .height(setup_height),
        .wrap_s(setup_wrap_s), .wrap_t(setup_wrap_t), .masked_s(setup_masked_s),
        .masked_t(setup_masked_t), .nearest, .last_level(setup_last_level),
        .level(c_level), .i0(c_i0), .i1(c_i1), .j0(c_j0), .j1(c_j1), .alpha(c_alpha),
        .beta(c_beta), .frac_u(c_frac_u), .frac_v(c_frac_v));
    logic [P-1:0] first;
    always_comb
        first = {f_level, f_i0 ^ PLANT_MASK, f_i1, f_j0, f_j1, f_alpha, f_beta, f_frac_u, f_frac_v,
                 c_level, c_i0, c_i1, c_j0, c_j1, c_alpha, c_beta, c_frac_u, c_frac_v,
                 trilinear && in_gamma != '0 && c_level != f_level};

    // --- The ranks 1 … RANKS, carrying both footprints ------------------------------------------------------------------
    logic [RANKS:0] moves;
    logic [RANKS:1] valid;
    logic [RANKS*P-1:0] payload;             // rank c at bits (c − 1)·P …
    for (genvar c = 0; c < RANKS; c++) begin : rank
        if (c == 0) begin : take
            always_ff @(posedge clk)
                if (moves[0]) payload[0+:P] <= first;
        end else begin : carry
            always_ff @(posedge clk)
                if (moves[c]) payload[c*P+:P] <= payload[(c-1)*P+:P];
        end
    end

    // --- Cycle LATENCY − 1: the split, the addresses and the border mask ----------------------
    logic [3:0] l_f_level, l_c_level;
    logic signed [15:0] l_f_i0, l_f_i1, l_f_j0, l_f_j1, l_c_i0, l_c_i1, l_c_j0, l_c_j1;
    logic [7:0] l_f_alpha, l_f_beta, l_c_alpha, l_c_beta;
    logic [21:0] l_f_frac_u, l_f_frac_v, l_c_frac_u, l_c_frac_v;
    logic l_two_levels;
    always_comb
        {l_f_level, l_f_i0, l_f_i1, l_f_j0, l_f_j1, l_f_alpha, l_f_beta, l_f_frac_u, l_f_frac_v,
         l_c_level, l_c_i0, l_c_i1, l_c_j0, l_c_j1, l_c_alpha, l_c_beta, l_c_frac_u, l_c_frac_v,
         l_two_levels} = payload[(RANKS-1)*P+:P];
    logic signed [15:0] f_block_u, f_block_v, c_block_u, c_block_v;
    logic [2:0] f_local_u, f_local_v, c_local_u, c_local_v;
    logic [21:0] f_drop_u, f_drop_v, c_drop_u, c_drop_v;
    logic [4*32-1:0] f_addr, c_addr;
    logic [3:0] f_border, c_border;
    texsim_address_layout #(.SUBTEXEL_BITS(SUBTEXEL_BITS), .LAYOUT(LAYOUT)) fine_layout (
        .level(l_f_level), .region(l_f_level), .i0(l_f_i0), .i1(l_f_i1), .j0(l_f_j0),
        .j1(l_f_j1), .frac_u(l_f_frac_u), .frac_v(l_f_frac_v), .nearest,
        .region_base(setup_region_base), .row_pitch(setup_row_pitch),
        .compressed(setup_compressed), .width(setup_width), .height(setup_height),
        .grid_du(setup_grid_du), .grid_dv(setup_grid_dv), .block16(setup_block16),
        .block_base(setup_block_base), .block_u(f_block_u),
        .block_v(f_block_v), .local_u(f_local_u), .local_v(f_local_v), .drop_u(f_drop_u),
        .drop_v(f_drop_v), .addr(f_addr), .border(f_border));
    texsim_address_layout #(.SUBTEXEL_BITS(SUBTEXEL_BITS), .LAYOUT(LAYOUT)) coarse_layout (
        .level(l_c_level), .region(l_f_level), .i0(l_c_i0), .i1(l_c_i1), .j0(l_c_j0),
        .j1(l_c_j1), .frac_u(l_c_frac_u), .frac_v(l_c_frac_v), .nearest,
        .region_base(setup_region_base), .row_pitch(setup_row_pitch),
        .compressed(setup_compressed), .width(setup_width), .height(setup_height),
        .grid_du(setup_grid_du), .grid_dv(setup_grid_dv), .block16(setup_block16),
        .block_base(setup_block_base), .block_u(c_block_u),
        .block_v(c_block_v), .local_u(c_local_u), .local_v(c_local_v), .drop_u(c_drop_u),
        .drop_v(c_drop_v), .addr(c_addr), .border(c_border));

    // Every output in one vector: the last rank's (the coarse level's 0 unless trilinear, as
    // the model leaves it) or the output register's.
    localparam int LO = 4 + 4 * 16 + 2 * 8 + 2 * 16 + 2 * 3 + 2 * 22 + 4 * 32 + 4; // one level
    logic [LO-1:0] f_out, c_out;
    logic [2*LO:0] last, out;
    always_comb begin
        f_out = {l_f_level, l_f_i0, l_f_i1, l_f_j0, l_f_j1, l_f_alpha, l_f_beta, f_block_u,
                 f_block_v, f_local_u, f_local_v, f_drop_u, f_drop_v, f_addr[0+:32], f_addr[32+:32],
                 f_addr[64+:32], f_addr[96+:32], f_border};
        c_out = trilinear ? {l_c_level, l_c_i0, l_c_i1, l_c_j0, l_c_j1, l_c_alpha, l_c_beta,
                             c_block_u, c_block_v, c_local_u, c_local_v, c_drop_u, c_drop_v,
                             c_addr[0+:32], c_addr[32+:32], c_addr[64+:32], c_addr[96+:32], c_border} : '0;
        last = {f_out, c_out, l_two_levels};
    end

    // The output register and the handshake (rtl/common/texsim_pipe_control.sv).
    texsim_pipe_control #(
        .RANKS(RANKS),
        .WIDTH(2 * LO + 1),
        .PLANT_NO_OUTPUT_REGISTER(PLANT_NO_OUTPUT_REGISTER)
    ) control (
        .clk, .rst_n, .in_valid, .in_ready, .out_valid, .out_ready, .moves, .valid,
        .last_data(last), .out_data(out)
    );
    assign {out_f_level, out_f_i0, out_f_i1, out_f_j0, out_f_j1, out_f_alpha, out_f_beta,
            out_f_block_u, out_f_block_v, out_f_local_u, out_f_local_v, out_f_drop_u,
            out_f_drop_v, out_f_addr0, out_f_addr1, out_f_addr2, out_f_addr3, out_f_border,
            out_c_level, out_c_i0, out_c_i1, out_c_j0, out_c_j1, out_c_alpha, out_c_beta,
            out_c_block_u, out_c_block_v, out_c_local_u, out_c_local_v, out_c_drop_u,
            out_c_drop_v, out_c_addr0, out_c_addr1, out_c_addr2, out_c_addr3, out_c_border,
            out_two_levels} = out;
endmodule
