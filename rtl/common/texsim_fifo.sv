// The FIFO between two RTL stages, as the timing model's TimedFifo (sim/timing/timed_fifo.hpp):
// registered flags, so the producer may push only if the FIFO held fewer than DEPTH entries at
// the start of the cycle (a pop in the same cycle frees its slot for the next), and the
// consumer sees an entry from the cycle after its push. A depth-1 FIFO passes one entry every
// two cycles; depth ≥ 2 sustains one per cycle.
module texsim_fifo #(
    parameter int DEPTH = 4, // timing.fifo_depth
    parameter int WIDTH = 8
) (
    input logic clk,
    input logic rst_n,
    input logic in_valid,
    output logic in_ready,
    input logic [WIDTH-1:0] in_data,
    output logic out_valid,
    input logic out_ready,
    output logic [WIDTH-1:0] out_data
);
    localparam int AW = DEPTH > 1 ? $clog2(DEPTH) : 1;
    localparam int CW = $clog2(DEPTH + 1);
    logic [WIDTH-1:0] slots[DEPTH];
    logic [AW-1:0] head, tail;
    logic [CW-1:0] count;
    logic push, pop;
    assign in_ready = count < CW'(DEPTH);
    assign out_valid = count != 0;
    assign out_data = slots[head];
    assign push = in_valid && in_ready;
    assign pop = out_valid && out_ready;
    // The next slot after p, modulo DEPTH.
    function automatic logic [AW-1:0] next(input logic [AW-1:0] p);
        next = p == AW'(DEPTH - 1) ? '0 : p + 1'b1;
    endfunction
    always_ff @(posedge clk)
        if (!rst_n) begin
            head <= '0;
            tail <= '0;
            count <= '0;
        end else begin
            if (push) tail <= next(tail);
            if (pop) head <= next(head);
            count <= count + CW'(push) - CW'(pop);
        end
    always_ff @(posedge clk)
        if (push) slots[tail] <= in_data;
endmodule
