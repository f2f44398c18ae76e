;*****************************************************************************
;* x86-optimized pixel kernels for the polaroverture filter
;* Copyright (c) 2026 the polaroverture developers
;*
;* This file is part of FFmpeg.
;*
;* FFmpeg is free software; you can redistribute it and/or
;* modify it under the terms of the GNU Lesser General Public
;* License as published by the Free Software Foundation; either
;* version 2.1 of the License, or (at your option) any later version.
;*
;* FFmpeg is distributed in the hope that it will be useful,
;* but WITHOUT ANY WARRANTY; without even the implied warranty of
;* MERCHANTABILITY or FITNESS FOR A PARTICULAR PURPOSE.  See the GNU
;* Lesser General Public License for more details.
;*
;* You should have received a copy of the GNU Lesser General Public
;* License along with FFmpeg; if not, write to the Free Software
;* Foundation, Inc., 51 Franklin Street, Fifth Floor, Boston, MA 02110-1301 USA
;*****************************************************************************

; Every kernel returns exactly what its C reference in vf_polaroverture_init.h
; returns. Whole vectors are done in SIMD and the last width % step samples
; one by one, so no kernel reads or writes past its row.

%include "libavutil/x86/x86util.asm"

; the C structs the kernels read (polaroverture.h, polaroverture_mask.h;
; x86/vf_polaroverture_init.c asserts the same offsets)
struc PORamp
    .k:           resd 1
    .d:           resd 1
    .m:           resd 1
    .scale:       resd 1
    .shift:       resd 1
    .invert:      resd 1
    .start_above: resd 1
    .start_below: resd 1
endstruc

struc POCodeRow
    .dx0:         resd 1
    .step:        resd 1
    .dy2:         resd 1
    .ady:         resd 1
    .num_x:       resd 1
    .num_y:       resd 1
    .inv_radius:  resd 1
    .base:        resd 1
    .quarter:     resd 1
    .rho_scale:   resd 1
    .rho_last:    resd 1
    .rho_stride:  resd 1
    .finite:      resd 1
endstruc

struc POSpinSteps
    .u0:          resq 8
    .turn:        resq 1
    .steps:       resd 1
    .size:        resd 1
    .enough:      resq 1
    .rho_step:    resq 1
    .rhos:        resd 1
    .lanes:       resd 1
endstruc

SECTION_RODATA 64

; 16 lanes where the AVX-512 kernels read them
pd_65535: times 16 dd 65535
pd_0to15: dd 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15
pd_abs:   times 16 dd 0x7fffffff
ps_0:     times 16 dd 0.0
ps_0_5:   times 16 dd 0.5
ps_1:     times 16 dd 1.0
ps_2:     times 16 dd 2.0
ps_8:     times 16 dd 8.0
ps_16:    times 16 dd 16.0
ps_inf:   times 16 dd 0x7f800000
ps_code_one:      times 16 dd 32760.0  ; PO_CODE_ONE
ps_code_spread:   times 16 dd 65534.0  ; PO_CODE_NEVER - 1
ps_reveal_unit:   times 16 dd 0x37800100 ; 1.0f / PO_REVEAL_ONE
pdbl_0_5: times 8 dq 0.5
pdbl_1:   times 8 dq 1.0
pd_16384: times 8 dd 16384
pw_32767: times 16 dw 32767

SECTION .text

%if ARCH_X86_64

; one sample of %2 bits at x of row %3 into register %1, or out of it
%macro LOAD_SAMPLE 3
%if %2 == 8
    movzx         %1, byte [%3 + xq]
%else
    movzx         %1, word [%3 + 2 * xq]
%endif
%endmacro

%macro STORE_SAMPLE 3
%if %2 == 8
    mov [%3 + xq], %1b
%else
    mov [%3 + 2 * xq], %1w
%endif
%endmacro

; one sample of %1 bits at x mixed by the weight in %2: dst = a + ((b - a) *
; w + 2^14) >> 15, which is the C reference's (a (2^15 - w) + b w + 2^14) >> 15
%macro MIX_SAMPLE 2
    LOAD_SAMPLE  t0d, %1, aq
    LOAD_SAMPLE  t1d, %1, bq
    sub          t1d, t0d
    imul         t1d, %2
    add          t1d, 16384
    sar          t1d, 15
    add          t0d, t1d
    STORE_SAMPLE  t0, %1, dstq
%endmacro

; the end of the SIMD loop over whole vectors (up to %1) and the start of
; the loop over the samples left, one by one
%macro NEXT_VECTOR_THEN_TAIL 1
    add           xq, step
    cmp           xq, %1
    jl .loop
.tail:
    cmp           xq, widthq
    jge .end
.tail_loop:
%endmacro

%macro NEXT_SAMPLE_THEN_RET 0
    inc           xq
    cmp           xq, widthq
    jl .tail_loop
.end:
    RET
%endmacro

; a hard edge: dst[x] = codes[x] < cut ? b[x] : a[x]
; %1: 8 or 16 bits per sample
%macro SELECT_CODES 1
cglobal polaroverture_select_codes_%1, 6, 10, 5, dst, a, b, codes, cut, width, \
                                               x, t0, t1, t2
%if %1 == 8
    %define step mmsize
%else
    %define step (mmsize / 2)
%endif
    ; only mixed tiles come here, so 1 <= cut <= 65535 and "code < cut" is
    ; "code saturated minus (cut - 1) is zero"
    lea          t0d, [cutq - 1]
    movd         xm0, t0d
    SPLATW        m0, xm0
    pxor          m1, m1
    xor           xq, xq
    mov          t0q, widthq
    and          t0q, -step
    jz .tail
.loop:
%if %1 == 8
    movu          m2, [codesq + 2 * xq]
    movu          m3, [codesq + 2 * xq + mmsize]
    psubusw       m2, m0
    psubusw       m3, m0
    pcmpeqw       m2, m1
    pcmpeqw       m3, m1
    packsswb      m2, m3
%if cpuflag(avx2)
    ; packsswb works within 128-bit lanes: put the quarters back in order
    vpermq        m2, m2, q3120
%endif
    movu          m3, [aq + xq]
    movu          m4, [bq + xq]
%else
    movu          m2, [codesq + 2 * xq]
    psubusw       m2, m0
    pcmpeqw       m2, m1
    movu          m3, [aq + 2 * xq]
    movu          m4, [bq + 2 * xq]
%endif
    pand          m4, m2
    pandn         m2, m3
    por           m2, m4
%if %1 == 8
    movu [dstq + xq], m2
%else
    movu [dstq + 2 * xq], m2
%endif
    NEXT_VECTOR_THEN_TAIL t0q
    LOAD_SAMPLE  t0d, %1, aq
    LOAD_SAMPLE  t1d, %1, bq
    movzx        t2d, word [codesq + 2 * xq]
    cmp          t2d, cutd
    cmovb        t0d, t1d
    STORE_SAMPLE  t0, %1, dstq
    NEXT_SAMPLE_THEN_RET
%endmacro

INIT_XMM sse2
SELECT_CODES 8
SELECT_CODES 16
INIT_YMM avx2
SELECT_CODES 8
SELECT_CODES 16

; the mix of 16 samples in words: m%1 = a + pmulhrsw(b - a, w), with b in
; m%2 (clobbered); pmulhrsw rounds as the C reference does
%macro MIX_WORDS 3 ; dst/a, b, weights
    psubw        m%2, m%1
    pmulhrsw     m%2, %3
    paddw        m%1, m%2
%endmacro

; 8-bit mix of 16 samples: MIX_WORDS as bytes in xm%1; w = 2^15 - 1 stands
; in for 2^15 exactly for every |b - a| <= 255. m%2 is clobbered.
%macro MIX16x8 4 ; dst/a, tmp, b address, weights
    vpmovzxbw    m%2, %3
    MIX_WORDS     %1, %2, %4
    vextracti128 xm%2, m%1, 1
    packuswb     xm%1, xm%2
%endmacro

; 16-bit mix of 8 samples in 32-bit lanes (|b - a| * 2^15 + 2^14 < 2^31):
; m%1 = a as dwords in, the mix as words in xm%1 out; m12 = 2^14; m%2 is
; clobbered
%macro MIX8x16 4 ; dst/a, tmp, b address, weights
    vpmovzxwd    m%2, %3
    psubd        m%2, m%1
    pmulld       m%2, %4
    paddd        m%2, m12
    psrad        m%2, 15
    paddd        m%1, m%2
    vextracti128 xm%2, m%1, 1
    packusdw     xm%1, xm%2
%endmacro

; A and B mixed by the weights in %2 (words for 8 and 14 bits, dwords for
; 16) over one vector of %1-bit samples at x. 14: 16-bit samples below 2^14,
; so that b - a and its product fit pmulhrsw, exact as in MIX16x8 (2^15 - 1
; stands in for 2^15 exactly for every |b - a| < 2^14)
%macro MIX_VECTOR 2
%if %1 == 8
    vpmovzxbw     m0, [aq + xq]
    MIX16x8        0, 1, [bq + xq], %2
    movu [dstq + xq], xm0
%elif %1 == 14
    movu          m0, [aq + 2 * xq]
    movu          m1, [bq + 2 * xq]
    MIX_WORDS      0, 1, %2
    movu [dstq + 2 * xq], m0
%else
    vpmovzxwd     m0, [aq + 2 * xq]
    MIX8x16        0, 1, [bq + 2 * xq], %2
    movu [dstq + 2 * xq], xm0
%endif
%endmacro

; one weight for the whole row, 0 < weight < 2^15
; %1: 8, 14 (16-bit samples below 2^14) or 16 bits per sample
%macro BLEND_UNIFORM 1
cglobal polaroverture_blend_uniform_%1, 5, 9, 13, dst, a, b, weight, width, \
                                                x, t0, t1, t2
%if %1 <= 14
    %define step 16
    mov          t0d, 32767
    cmp          t0d, weightd
    cmova        t0d, weightd
    movd         xm3, t0d
    vpbroadcastw  m3, xm3
%else
    %define step 8
    movd         xm3, weightd
    vpbroadcastd  m3, xm3
    mova         m12, [pd_16384]
%endif
    xor           xq, xq
    mov          t2q, widthq
    and          t2q, -step
    jz .tail
.loop:
    MIX_VECTOR    %1, m3
    NEXT_VECTOR_THEN_TAIL t2q
    MIX_SAMPLE    %1, weightd
    NEXT_SAMPLE_THEN_RET
%endmacro

; The soft edge's weights of 16 codes at %2 in the words of m%1, as
; ff_polaroverture_ramp_weight() (not inverted: see BLEND_RAMP): u = d -
; min(code - start_above + start_below, d) with saturating words is
; clip(k - code, 0, d); x = ((u << shift) m) >> 16; x^2 and x^3 as rounded
; Q15 products; w = 3 x^2 - 2 x^3, up to 2^15. Keeps m8 = start_above,
; m9 = start_below, m10 = d, m11 = m, xm14 = shift; m%3 is clobbered.
%macro RAMP16 3
    movu         m%1, %2
    psubusw      m%1, m8
    paddusw      m%1, m9
    pminuw       m%1, m10
    psubw        m%1, m10, m%1          ; u
    psllw        m%1, xm14
    pmulhuw      m%1, m11               ; x
    pmulhrsw     m%3, m%1, m%1          ; x^2
    pmulhrsw     m%1, m%3               ; x^3
    psubw        m%1, m%3, m%1
    paddw        m%1, m%1
    paddw        m%1, m%3               ; w
%endmacro

; a soft edge: dst[x] = A and B mixed by the ramp's weight of codes[x]
; %1: 8, 14 (16-bit samples below 2^14) or 16 bits per sample
%macro BLEND_RAMP 1
cglobal polaroverture_blend_ramp_%1, 6, 10, 15, dst, a, b, codes, ramp, width, \
                                             x, t0, t1, t2
    vpbroadcastw  m8, [rampq + PORamp.start_above]
    vpbroadcastw  m9, [rampq + PORamp.start_below]
    vpbroadcastw m10, [rampq + PORamp.d]
    vpbroadcastw m11, [rampq + PORamp.m]
    movd        xm14, [rampq + PORamp.shift]
%if %1 <= 14
    mova         m13, [pw_32767]
%else
    mova         m12, [pd_16384]
%endif
    ; inverted, B's weight is 2^15 - w: the C reference's mix of A and B by
    ; 2^15 - w is exactly its mix of B and A by w
    cmp    dword [rampq + PORamp.invert], 0
    je .no_invert
    xchg          aq, bq
.no_invert:
    xor           xq, xq
    mov          t2q, widthq
    %define step 16
%if %1 == 8
    ; 32 samples a loop, one full store: the 16-sample loop's lane
    ; extraction and loop count were a tenth of its instructions
    and          t2q, -32
    jz .vector16
.loop32:
    RAMP16         2, [codesq + 2 * xq], 4
    RAMP16         3, [codesq + 2 * xq + mmsize], 4
    ; 2^15 - 1 stands in for 2^15 (see MIX16x8)
    pminuw        m2, m13
    pminuw        m3, m13
    vpmovzxbw     m0, [aq + xq]
    vpmovzxbw     m1, [bq + xq]
    MIX_WORDS      0, 1, m2
    vpmovzxbw     m5, [aq + xq + 16]
    vpmovzxbw     m6, [bq + xq + 16]
    MIX_WORDS      5, 6, m3
    ; packuswb works within 128-bit lanes: put the quarters back in order
    packuswb      m0, m5
    vpermq        m0, m0, q3120
    movu [dstq + xq], m0
    add           xq, 32
    cmp           xq, t2q
    jl .loop32
.vector16:
    mov          t2q, widthq
%endif
    and          t2q, -step
    cmp           xq, t2q
    jge .tail
.loop:
    RAMP16         2, [codesq + 2 * xq], 4
%if %1 <= 14
    pminuw        m2, m13
    MIX_VECTOR    %1, m2
%else
    vpmovzxwd     m3, xm2
    vextracti128 xm2, m2, 1
    vpmovzxwd     m2, xm2
    MIX_VECTOR    16, m3
    vpmovzxwd     m0, [aq + 2 * xq + 16]
    MIX8x16        0, 1, [bq + 2 * xq + 16], m2
    movu [dstq + 2 * xq + 16], xm0
%endif
    NEXT_VECTOR_THEN_TAIL t2q
    ; the weight of one code, in t2
    movzx        t0d, word [codesq + 2 * xq]
    mov          t1d, [rampq + PORamp.k]
    sub          t1d, t0d
    xor          t0d, t0d
    test         t1d, t1d
    cmovs        t1d, t0d
    cmp          t1d, [rampq + PORamp.d]
    cmova        t1d, [rampq + PORamp.d]       ; u
    imul         t1d, [rampq + PORamp.scale]
    imul         t1d, [rampq + PORamp.m]       ; below 2^32: the low half is exact
    shr          t1d, 16                ; x
    mov          t2d, t1d
    imul         t2d, t2d
    add          t2d, 16384
    shr          t2d, 15                ; x^2
    mov          t0d, t2d
    imul         t0d, t1d
    add          t0d, 16384
    shr          t0d, 15                ; x^3
    lea          t2d, [t2d + 2 * t2d]
    sub          t2d, t0d
    sub          t2d, t0d               ; w
    MIX_SAMPLE    %1, t2d
    NEXT_SAMPLE_THEN_RET
%endmacro

INIT_YMM avx2
BLEND_UNIFORM 8
BLEND_UNIFORM 14
BLEND_UNIFORM 16
BLEND_RAMP 8
BLEND_RAMP 14
BLEND_RAMP 16

; The threshold kernels: the switching codes of samples [start, end) of one
; row segment (POCodeRow at rowq), eight samples at a time, with the same
; single precision operations in the same order as the C references in
; polaroverture_mask.h. A last vector of fewer samples is computed whole (its
; table indices stay within the table: the diamond angle is within the
; quadrant for any dx, and r is clipped to the map) and stored sample by
; sample.

; row constants: m7 = base, m8 = 1 / R (curve) or rho_scale (spin), [rsp] =
; num_x, [rsp + mmsize] = |dy| num_y, [rsp + 2 mmsize] = quarter, m11 = |dy|,
; m12 = dy^2, m13 = dx0, m14 = step, m15 = x of the vector's samples
%macro ROW_CONSTANTS 1 ; offset of m8's field
    vbroadcastss m13, [rowq + POCodeRow.dx0]
    vbroadcastss m14, [rowq + POCodeRow.step]
    vbroadcastss m12, [rowq + POCodeRow.dy2]
    vbroadcastss m11, [rowq + POCodeRow.ady]
    vbroadcastss  m1, [rowq + POCodeRow.quarter]
    movu [rsp + 2 * mmsize], m1
    vbroadcastss  m2, [rowq + POCodeRow.num_x]
    movu      [rsp], m2
    vbroadcastss  m2, [rowq + POCodeRow.num_y]
    mulps         m2, m11
    movu [rsp + mmsize], m2
    vbroadcastss  m8, [rowq + %1]
    vpbroadcastd  m7, [rowq + POCodeRow.base]
    movd        xm15, startd
    vpbroadcastd m15, xm15
    paddd        m15, [pd_0to15]
    cvtdq2ps     m15, m15               ; exact below 2^24
%endmacro

; ff_polaroverture_row_polar() of the vector at m15: m%1 = r, m%2 = u; then
; m15 = the next vector's x; m1, m2 clobbered
%macro ROW_POLAR 2
    mulps        m%1, m15, m14
    addps        m%1, m13               ; dx
    andps         m1, m%1, [pd_abs]     ; |dx|
    mulps        m%1, m%1
    addps        m%1, m12
    sqrtps       m%1, m%1               ; r
    addps         m2, m1, m11           ; s = |dx| + |dy|
    mulps        m%2, m1, [rsp]
    addps        m%2, [rsp + mmsize]
    divps        m%2, m2                ; within [0, 1]: no product
    mulps        m%2, [rsp + 2 * mmsize] ; overflows, however far the center
    ; 0 / 0 at the center is NaN, which maxps replaces by its second operand
    maxps        m%2, [ps_0]            ; u
%if mmsize == 64
    addps        m15, [ps_16]
%else
    addps        m15, [ps_8]
%endif
%endmacro

; ff_polaroverture_lerp(m%1, m%2, m%3) into m%1; m%2, m%4, m%5 clobbered
%macro LERP 5
    subps        m%4, m%2, m%1
    mulps        m%4, m%3
    addps        m%4, m%1               ; v0 + (v1 - v0) frac
%if cpuflag(avx512)
    vcmpps        k1, m%3, [ps_0_5], 1  ; frac < 0.5
    vblendmps    m%5 {k1}, m%2, m%1     ; the nearest
    subps        m%1, m%1
    subps        m%2, m%2
    vcmpps        k1, m%1, m%2, 7       ; both finite: v - v is not NaN
    vblendmps    m%1 {k1}, m%5, m%4
%else
    vcmpps       m%5, m%3, [ps_0_5], 1  ; frac < 0.5
    vblendvps    m%5, m%2, m%1, m%5     ; the nearest
    subps        m%1, m%1
    subps        m%2, m%2
    vcmpps       m%1, m%1, m%2, 7       ; both finite: v - v is not NaN
    vblendvps    m%1, m%5, m%4, m%1
%endif
%endmacro

; m%1 = the pairs of floats of the table at %4 at the offsets of samples %3,
; %3 + 1 | %3 + 4, %3 + 5 | ... (two a 128-bit lane) at [rsp + offsets];
; m%2 clobbered. Plain 8-byte
; loads: vgatherdpd made the builds 13-15% slower on AMD Zen 4, and gathers
; are slow on Zen 1-3 and Haswell too (AV_CPU_FLAG_SLOW_GATHER)
%macro LOAD_PAIRS 4
%assign %%lane 0
%rep mmsize / 16
%if %%lane
    %define %%pair xm%2
%else
    %define %%pair xm%1
%endif
    mov          t1d, [rsp + offsets + 4 * %3 + 16 * %%lane]
    mov          t2d, [rsp + offsets + 4 * %3 + 16 * %%lane + 4]
    movq      %%pair, [%4 + 4 * t1q]
    movhps    %%pair, [%4 + 4 * t2q]
%if %%lane
    vinsertf128  m%1, m%1, xm%2, %%lane
%endif
%assign %%lane %%lane + 1
%endrep
%endmacro

; m%1, m%2 = the 32 bits of the spin map at tableq and nextq at the offsets
; of the vector's samples at [rsp + offsets]: each holds a sample's reveal
; times at its column and the next one, 16 bits each; m5, m6 clobbered
%macro LOAD_WORD_PAIRS 2
    LOAD_WORD_QUAD %1, %2, 0            ; samples 0-3
%assign %%quad 1
%rep mmsize / 16 - 1
    LOAD_WORD_QUAD  5,  6, 16 * %%quad  ; the next four
    vinserti128  m%1, m%1, xm5, %%quad
    vinserti128  m%2, m%2, xm6, %%quad
%assign %%quad %%quad + 1
%endrep
%endmacro

; xm%1, xm%2 = the 32 bits at tableq, nextq of four samples' offsets at
; [rsp + offsets + %3]
%macro LOAD_WORD_QUAD 3
    mov          t1d, [rsp + offsets + %3]
    mov          t2d, [rsp + offsets + %3 + 4]
    movd        xm%1, [tableq + 2 * t1q]
    pinsrd      xm%1, [tableq + 2 * t2q], 1
    movd        xm%2, [nextq + 2 * t1q]
    pinsrd      xm%2, [nextq + 2 * t2q], 1
    mov          t1d, [rsp + offsets + %3 + 8]
    mov          t2d, [rsp + offsets + %3 + 12]
    pinsrd      xm%1, [tableq + 2 * t1q], 2
    pinsrd      xm%1, [tableq + 2 * t2q], 3
    pinsrd      xm%2, [nextq + 2 * t1q], 2
    pinsrd      xm%2, [nextq + 2 * t2q], 3
%endmacro

; the reveal times of the pairs of m1 (this direction) and m2 (the next
; one) as floats, ff_polaroverture_reveal_units(): m5, m1 at the column and
; the next one, m4, m3 those of the next direction; with %1, +inf for never
; (m6 clobbered)
%macro REVEAL_UNITS 0-1
    psrld         m3, m2, 16
    pand          m4, m2, [pd_65535]
    pand          m5, m1, [pd_65535]
    psrld         m1, 16
%rep 4
%if %0 && cpuflag(avx512)
    vpcmpeqd      k1, m5, [pd_65535]
    cvtdq2ps      m5, m5
    vmovups       m5 {k1}, [ps_inf]
%elif %0
    pcmpeqd       m6, m5, [pd_65535]
    cvtdq2ps      m5, m5
    vblendvps     m5, m5, [ps_inf], m6
%else
    cvtdq2ps      m5, m5
%endif
    SWAP           5, 1, 4, 3           ; the next of the four
%endrep
%endmacro

; %1: curve or spin, %2: linear or spread
%macro THRESHOLD_CODES 2
%ifidn %1, curve
cglobal polaroverture_codes_%2, 5, 9, 16, 4 * mmsize, codes, table, row, \
                                                     start, end, x, t0, t1, t2
    %define offsets (3 * mmsize)
    ROW_CONSTANTS 24                    ; 1 / R
%else
cglobal polaroverture_codes_spin_%2, 5, 10, 16, 7 * mmsize, codes, table, \
                                            row, start, end, x, t0, t1, t2, next
    %define offsets (6 * mmsize)
    ROW_CONSTANTS 36                    ; rho_scale
    vpbroadcastd  m1, [rowq + POCodeRow.rho_stride]
    movu [rsp + 3 * mmsize], m1         ; the map's row length
    movsxd       t0q, dword [rowq + POCodeRow.rho_stride]
    lea        nextq, [tableq + 2 * t0q] ; the next direction's row
    vbroadcastss  m1, [rowq + POCodeRow.rho_last]
    movu [rsp + 4 * mmsize], m1         ; the last column
%endif
    mov           xq, startq
    cmp           xq, endq
    jge .end
    ; each vector's square root and division go ahead of the previous
    ; vector's lookups, which would otherwise wait on them (builds 16-20%
    ; faster on AMD Zen 4)
    ROW_POLAR      9, 10
.loop:
    mova          m0, m9
    mova          m3, m10
    ROW_POLAR      9, 10
    cvttps2dq     m4, m3
    cvtdq2ps      m5, m4
    subps         m3, m5                ; frac of the direction
    paddd         m4, m7
%ifidn %1, curve
    movu [rsp + offsets], m4
    LOAD_PAIRS     1, 5, 0, tableq
    LOAD_PAIRS     2, 5, 2, tableq
    ; within each 128-bit lane: the entries, then the entries after them,
    ; of samples 0-3, 4-7, ...
    shufps        m5, m1, m2, q2020
    shufps        m2, m1, m2, q3131
    LERP           5, 2, 3, 1, 4        ; 1 / |f|
    mulps         m0, m8
    mulps         m0, m5                ; T = r / R / |f|, inf or NaN where
                                        ; |f| is 0 or NaN
%else
    pmulld        m4, [rsp + 3 * mmsize]
    mulps         m0, m8
    minps         m0, [rsp + 4 * mmsize] ; r in map columns
    cvttps2dq     m5, m0
    cvtdq2ps      m6, m5
    subps         m0, m6                ; frac of r
    paddd         m4, m5
    movu [rsp + 5 * mmsize], m3         ; frac of the direction
    movu [rsp + offsets], m4
    LOAD_WORD_PAIRS 1, 2                ; this direction, the next one
    ; where none of the four is never (most vectors: never is the map's
    ; tail), the lerps are plain; POCodeRow.finite says so for the whole
    ; segment (builds 4-7% faster, measured with the float map)
    cmp    dword [rowq + POCodeRow.finite], 0
    jne .plain
%if cpuflag(avx512)
    vpternlogd    m6, m6, m6, 0xff
    vpcmpeqw      k1, m1, m6
    vpcmpeqw      k2, m2, m6
    kortestd      k1, k2
%else
    pcmpeqw       m6, m6
    pcmpeqw       m5, m1, m6
    pcmpeqw       m6, m2
    por           m5, m6
    ptest         m5, m5
%endif
    jnz .nonfinite
.plain:
    REVEAL_UNITS
    subps         m1, m5
    mulps         m1, m0
    addps         m5, m1                ; v0 + (v1 - v0) frac, as in LERP
    subps         m3, m4
    mulps         m3, m0
    addps         m4, m3
    movu          m3, [rsp + 5 * mmsize]
    subps         m4, m5
    mulps         m4, m3
    addps         m5, m4
    jmp .reveal
.nonfinite:
    REVEAL_UNITS   never
    LERP           5, 1, 0, 2, 6        ; this direction's reveal time
    LERP           4, 3, 0, 2, 6        ; the next direction's
    movu          m3, [rsp + 5 * mmsize]
    LERP           5, 4, 3, 1, 2
.reveal:
    mulps         m0, m5, [ps_reveal_unit] ; T, the reveal time
%endif
    ; the code of T, PO_CODE_NEVER where the range test is false
%if cpuflag(avx512)
    %define in_range k1
%else
    %define in_range m3
%endif
%ifidn %2, linear
    vcmpps  in_range, m0, [ps_2], 2     ; T <= 2, false for NaN
    mulps         m0, [ps_code_one]
%else
    vcmpps  in_range, m0, [ps_inf], 1   ; T < inf, false for NaN
    addps         m1, m0, [ps_1]
    divps         m0, m1
    mulps         m0, [ps_code_spread]
%endif
%if cpuflag(avx512)
    vrndscaleps   m0, m0, 2             ; ceil
    cvttps2dq     m0, m0
    mova          m1, [pd_65535]
    vpblendmd     m1 {k1}, m1, m0
    vpmovusdw    ym0, m1
    %define codes_words ym0
%else
    roundps       m0, m0, 2             ; ceil
    cvttps2dq     m0, m0
    mova          m1, [pd_65535]
    vblendvps     m0, m1, m0, m3
    vextracti128 xm1, m0, 1
    packusdw     xm0, xm1
    %define codes_words xm0
%endif
    lea          t0q, [xq + mmsize / 4]
    cmp          t0q, endq
    jg .last
    movu [codesq + 2 * xq], codes_words
    mov           xq, t0q
    cmp           xq, endq
    jl .loop
    RET
.last:
    ; the row's last samples, one by one (the row constants at [rsp] are
    ; no longer needed)
    movu      [rsp], codes_words
    xor          t0d, t0d
.tail:
    mov          t1d, [rsp + 2 * t0q]
    mov [codesq + 2 * xq], t1w
    inc          t0d
    inc           xq
    cmp           xq, endq
    jl .tail
.end:
    RET
%endmacro

INIT_YMM avx2
THRESHOLD_CODES curve, linear
THRESHOLD_CODES curve, spread
THRESHOLD_CODES spin, linear
THRESHOLD_CODES spin, spread

%if HAVE_AVX512_EXTERNAL
INIT_ZMM avx512
THRESHOLD_CODES curve, linear
THRESHOLD_CODES curve, spread
THRESHOLD_CODES spin, linear
THRESHOLD_CODES spin, spread
%endif

; lo[t], hi[t] = the smallest and largest code of rows x 64 codes at
; codes + 64 t, rows stride codes apart, for t < tiles (rows >= 1)
INIT_YMM avx2
cglobal polaroverture_tile_range, 6, 8, 6, lo, hi, codes, stride, rows, \
                                           tiles, y, ptr
    add      strideq, strideq           ; bytes
    pcmpeqw       m5, m5
    test      tilesq, tilesq
    jz .end
.tile:
    mova          m0, m5                ; min
    pxor          m1, m1                ; max
    mov         ptrq, codesq
    mov           yq, rowsq
.row:
%assign i 0
%rep 4
    movu          m2, [ptrq + i]
    pminuw        m0, m2
    pmaxuw        m1, m2
%assign i i + mmsize
%endrep
    add         ptrq, strideq
    dec           yq
    jnz .row
    vextracti128 xm2, m0, 1
    pminuw       xm0, xm2
    phminposuw   xm0, xm0
    movd          yd, xm0               ; y is free after the rows
    mov       [loq], yw
    ; the largest is the complement of the smallest complement
    vextracti128 xm2, m1, 1
    pmaxuw       xm1, xm2
    pxor         xm1, xm5
    phminposuw   xm1, xm1
    movd          yd, xm1
    not           yd
    mov       [hiq], yw
    add          loq, 2
    add          hiq, 2
    add       codesq, 2 * 64
    dec       tilesq
    jnz .tile
.end:
    RET

; the half of a vector's width that holds a dword of each double lane: xm
; of a ymm of four directions, ym of a zmm of eight
%macro SPIN_LANES 0
%if mmsize == 64
    %define lanes 8
    %define H(n) ym %+ n
%else
    %define lanes 4
    %define H(n) xm %+ n
%endif
%endmacro

; reach[lanes n + k] for n in [0, steps]: the running maximum of
; n / steps * |f(u0[k] - n turn)|, a direction a double lane, in double as
; spin_reach_c() in polaroverture_mask.c computes it (steps and the table
; size are powers of two: multiplying by their reciprocals is exact), up to
; the first n at which all lanes have reached enough as floats
; m8 = u0, m9 = turn, m10 = 1 / steps, m11 = size, m12 = 1 / size,
; H(13) = size - 1, m14 = n, m15 = the running maximum
%macro SPIN_REACH 0
SPIN_LANES
cglobal polaroverture_spin_reach, 3, 8, 16, 32, reach, theta, steps, n, last, \
                                               done, t0, t1
    movu          m8, [stepsq + POSpinSteps.u0]
    vbroadcastsd  m9, [stepsq + POSpinSteps.turn]
    mov           nd, [stepsq + POSpinSteps.steps]
    mov        lastd, [stepsq + POSpinSteps.size]
    movd         xm0, nd
    vcvtdq2pd    xm0, xm0
    movsd        xm1, [pdbl_1]
    divsd        xm1, xm0
    vbroadcastsd m10, xm1
    movd         xm0, lastd
    vcvtdq2pd    xm0, xm0
    vbroadcastsd m11, xm0
    movsd        xm1, [pdbl_1]
    divsd        xm1, xm0
    vbroadcastsd m12, xm1
    dec        lastd
    movd        xm13, lastd
    vpbroadcastd H(13), xm13
    mov        lastd, nd                ; steps
    mova         m14, [pdbl_1]
    xorpd        m15, m15
    movu     [reachq], H(15)
    mov           nq, 1
.loop:
    mulpd         m0, m14, m9
    subpd         m0, m8, m0            ; u = u0 - n turn
    ; one turn back into the table: u - floor(u / size) size
    mulpd         m1, m0, m12
    vcvttpd2dq  H(1), m1
    vcvtdq2pd     m1, H(1)              ; turns, truncated
    mulpd         m2, m1, m11
%if cpuflag(avx512)
    vcmppd        k1, m0, m2, 1         ; u < turns size: one turn fewer
    subpd         m1 {k1}, m1, [pdbl_1]
%else
    vcmppd        m2, m0, m2, 1
    andpd         m2, [pdbl_1]
    subpd         m1, m2
%endif
    mulpd         m1, m11
    subpd         m0, m1                ; u within [0, size]
    vcvttpd2dq  H(1), m0
    pxor        H(2), H(2)
    pmaxsd      H(1), H(2)
    pminsd      H(1), H(13)             ; i
    vcvtdq2pd     m2, H(1)
    subpd         m0, m2                ; frac
    ; theta[i] and theta[i + 1] of each direction, as one double (plain
    ; loads, as in LOAD_PAIRS), four directions a 128-bit lane
    movu      [rsp], H(1)
%assign %%quad 0
%rep lanes / 4
    mov          t0d, [rsp + 16 * %%quad]
    mov          t1d, [rsp + 16 * %%quad + 4]
    movq         xm6, [thetaq + 4 * t0q]
    movhps       xm6, [thetaq + 4 * t1q]
    mov          t0d, [rsp + 16 * %%quad + 8]
    mov          t1d, [rsp + 16 * %%quad + 12]
    movq         xm7, [thetaq + 4 * t0q]
    movhps       xm7, [thetaq + 4 * t1q]
%if %%quad
    vinsertf128 H(4), H(4), xm6, 1
    vinsertf128 H(5), H(5), xm7, 1
%else
    SWAP           4, 6
    SWAP           5, 7
%endif
%assign %%quad %%quad + 1
%endrep
    shufps      H(6), H(4), H(5), q2020
    shufps      H(5), H(4), H(5), q3131
    vcvtps2pd     m6, H(6)              ; v0
    vcvtps2pd     m5, H(5)              ; v1
    ; the lerp of ff_polaroverture_lerp(), in double
    subpd         m7, m5, m6
    mulpd         m7, m0
    addpd         m7, m6                ; v0 + (v1 - v0) frac
%if cpuflag(avx512)
    vcmppd        k1, m0, [pdbl_0_5], 1 ; frac < 0.5
    vblendmpd     m2 {k1}, m5, m6       ; the nearest
    subpd         m6, m6
    subpd         m5, m5
    vcmppd        k1, m6, m5, 7         ; both finite
    vblendmpd     m7 {k1}, m2, m7       ; |f|
%else
    vcmppd        m2, m0, [pdbl_0_5], 1
    vblendvpd     m2, m5, m6, m2
    subpd         m6, m6
    subpd         m5, m5
    vcmppd        m6, m6, m5, 7
    vblendvpd     m7, m2, m7, m6
%endif
    mulpd         m1, m14, m10          ; p
    mulpd         m7, m1
    ; the larger, or the maximum so far where p |f| is NaN: vmaxpd, as
    ; x86inc's maxpd may swap the operands (it counts as commutative)
    vmaxpd       m15, m7, m15
    vcvtpd2ps   H(7), m15
    add       reachq, 4 * lanes
    movu     [reachq], H(7)
    vcvtps2pd     m7, H(7)
    vbroadcastsd  m1, [stepsq + POSpinSteps.enough]
%if cpuflag(avx512)
    vcmppd        k1, m7, m1, 13        ; >= enough
    kortestb      k1, k1
    jc .end                             ; all of them
%else
    vcmppd        m7, m7, m1, 13
    vmovmskpd  doned, m7
    cmp        doned, 15
    je .end
%endif
    addpd        m14, [pdbl_1]
    inc           nq
    cmp           nq, lastq
    jle .loop
.end:
    RET
%endmacro

INIT_YMM avx2
SPIN_REACH
%if HAVE_AVX512_EXTERNAL
INIT_ZMM avx512
SPIN_REACH
%endif

%endif ; ARCH_X86_64
