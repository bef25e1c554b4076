; dot3.s -- the dot product of two 3-vectors, once per set point (docs/isa.md).
;
; Per set point the host sends six words on IB: a1 b1 a2 b2 a3 b3.  The program writes
; one word to OB, a . b = (a1*b1 + a2*b2) + a3*b3, and loops forever.  Assemble and look:
;
;     apacc asm examples/dot3.s -o dot3.bin && apacc disasm dot3.bin --hex
;
; Timing (docs/isa.md, "Timing"): an IB transfer in cycle t is readable from t+1; an add or a
; multiply issued in t writes its result at the end of t+4 and is readable from t+5.  The
; cycle of each word in the 21-cycle body is in its comment.  The chain that sets the length
; is p2 (c5) -> s (c10) -> d (c15) -> OB (c20); the third multiply rides in the same word as
; the first add, so both pipelines work at once.
;
; Registers: r1-r3 = a, r4-r6 = b, r10-r12 = products, r13 = p1+p2, r14 = the dot product.
; Bus check (docs/isa.md, "Input bus"): the only word issuing both units is c10, so c14 must
; not read IB (it is a nop); at the end of c6 the IB write and p1 land together, 2 writes.

top:    r1 = ib                         ; c0  a1
        r4 = ib                         ; c1  b1
        r10 = r1 * r4                   ; c2  p1 = a1*b1        lands end c6, readable c7
        r2 = ib                         ; c3  a2
        r5 = ib                         ; c4  b2
        r11 = r2 * r5                   ; c5  p2 = a2*b2        readable c10
        r3 = ib                         ; c6  a3
        r6 = ib                         ; c7  b3
        nop                             ; c8  waiting for p2
        nop                             ; c9
        r13 = r10 + r11 | r12 = r3 * r6 ; c10 s = p1+p2, p3 = a3*b3, both readable c15
        nop                             ; c11
        nop                             ; c12
        nop                             ; c13
        nop                             ; c14 (no IB read here: c10 issued both units)
        r14 = r13 + r12                 ; c15 d = s + p3        readable c20
        nop                             ; c16
        nop                             ; c17
        nop                             ; c18
        nop                             ; c19
        ob = r14 | goto top             ; c20 send d, next set point (no delay slot)
