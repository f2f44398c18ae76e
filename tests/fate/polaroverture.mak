# polaroverture: framecrc of each format family, the paper's configuration
# and each option. The graphs are in tests/filtergraphs/polaroverture-*.
FATE_POLAROVERTURE_TESTS = 1x1 area expr fade gbrap gbrp12 gray gray16 half invert odd420 paper spin spingaps yuv410p yuv411p yuv420p yuv422p10 yuv440p yuva420p10 yuva444p16 yuvj420p 

FATE_POLAROVERTURE-$(call FILTERFRAMECRC, POLAROVERTURE TESTSRC2 SMPTEHDBARS COLOR FORMAT SCALE, FILE_PROTOCOL) += \
    $(FATE_POLAROVERTURE_TESTS:%=fate-filter-polaroverture-%)

fate-filter-polaroverture-1x1: tests/data/filtergraphs/polaroverture-1x1
fate-filter-polaroverture-1x1: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-1x1

fate-filter-polaroverture-area: tests/data/filtergraphs/polaroverture-area
fate-filter-polaroverture-area: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-area

fate-filter-polaroverture-expr: tests/data/filtergraphs/polaroverture-expr
fate-filter-polaroverture-expr: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-expr

fate-filter-polaroverture-fade: tests/data/filtergraphs/polaroverture-fade
fate-filter-polaroverture-fade: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-fade

fate-filter-polaroverture-gbrap: tests/data/filtergraphs/polaroverture-gbrap
fate-filter-polaroverture-gbrap: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-gbrap

fate-filter-polaroverture-gbrp12: tests/data/filtergraphs/polaroverture-gbrp12
fate-filter-polaroverture-gbrp12: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-gbrp12

fate-filter-polaroverture-gray: tests/data/filtergraphs/polaroverture-gray
fate-filter-polaroverture-gray: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-gray

fate-filter-polaroverture-gray16: tests/data/filtergraphs/polaroverture-gray16
fate-filter-polaroverture-gray16: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-gray16

fate-filter-polaroverture-half: tests/data/filtergraphs/polaroverture-half
fate-filter-polaroverture-half: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-half

fate-filter-polaroverture-invert: tests/data/filtergraphs/polaroverture-invert
fate-filter-polaroverture-invert: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-invert

fate-filter-polaroverture-odd420: tests/data/filtergraphs/polaroverture-odd420
fate-filter-polaroverture-odd420: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-odd420

fate-filter-polaroverture-paper: tests/data/filtergraphs/polaroverture-paper
fate-filter-polaroverture-paper: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-paper

fate-filter-polaroverture-spin: tests/data/filtergraphs/polaroverture-spin
fate-filter-polaroverture-spin: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-spin

# a turn too short to reach between the petals: never in the map
fate-filter-polaroverture-spingaps: tests/data/filtergraphs/polaroverture-spingaps
fate-filter-polaroverture-spingaps: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-spingaps

fate-filter-polaroverture-yuv410p: tests/data/filtergraphs/polaroverture-yuv410p
fate-filter-polaroverture-yuv410p: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuv410p

fate-filter-polaroverture-yuv411p: tests/data/filtergraphs/polaroverture-yuv411p
fate-filter-polaroverture-yuv411p: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuv411p

fate-filter-polaroverture-yuv420p: tests/data/filtergraphs/polaroverture-yuv420p
fate-filter-polaroverture-yuv420p: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuv420p

fate-filter-polaroverture-yuv422p10: tests/data/filtergraphs/polaroverture-yuv422p10
fate-filter-polaroverture-yuv422p10: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuv422p10

fate-filter-polaroverture-yuv440p: tests/data/filtergraphs/polaroverture-yuv440p
fate-filter-polaroverture-yuv440p: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuv440p

fate-filter-polaroverture-yuva420p10: tests/data/filtergraphs/polaroverture-yuva420p10
fate-filter-polaroverture-yuva420p10: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuva420p10

fate-filter-polaroverture-yuva444p16: tests/data/filtergraphs/polaroverture-yuva444p16
fate-filter-polaroverture-yuva444p16: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuva444p16

fate-filter-polaroverture-yuvj420p: tests/data/filtergraphs/polaroverture-yuvj420p
fate-filter-polaroverture-yuvj420p: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuvj420p

# polarswitch: switch and cut sequences driven by sendcmd, with audio, an
# input that ends, inputs of other rates; the graphs are in
# tests/filtergraphs/polarswitch-*.
FATE_POLARSWITCH_TESTS = audio held rates switch

FATE_POLAROVERTURE-$(call FILTERFRAMECRC, POLARSWITCH TESTSRC2 SENDCMD SPLIT NEGATE HFLIP TRIM FORMAT, FILE_PROTOCOL) += \
    $(filter-out fate-filter-polarswitch-audio,$(FATE_POLARSWITCH_TESTS:%=fate-filter-polarswitch-%))
FATE_POLAROVERTURE-$(call FILTERFRAMECRC, POLARSWITCH TESTSRC2 SENDCMD SPLIT NEGATE FORMAT AEVALSRC ARESAMPLE AFORMAT, FILE_PROTOCOL) += \
    fate-filter-polarswitch-audio

fate-filter-polarswitch-audio: tests/data/filtergraphs/polarswitch-audio
fate-filter-polarswitch-audio: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polarswitch-audio -map "[v]" -map "[a]"

fate-filter-polarswitch-held: tests/data/filtergraphs/polarswitch-held
fate-filter-polarswitch-held: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polarswitch-held

fate-filter-polarswitch-rates: tests/data/filtergraphs/polarswitch-rates
fate-filter-polarswitch-rates: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polarswitch-rates

fate-filter-polarswitch-switch: tests/data/filtergraphs/polarswitch-switch
fate-filter-polarswitch-switch: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polarswitch-switch

# polarmask: the threshold map of a rose with area timing off the centre,
# and of a half-angle cardioid with a short reach on an odd size
FATE_POLARMASK_TESTS = area half

FATE_POLAROVERTURE-$(call FILTERFRAMECRC, POLARMASK, FILE_PROTOCOL) += \
    $(FATE_POLARMASK_TESTS:%=fate-filter-polarmask-%)

fate-filter-polarmask-area: tests/data/filtergraphs/polarmask-area
fate-filter-polarmask-area: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polarmask-area

fate-filter-polarmask-half: tests/data/filtergraphs/polarmask-half
fate-filter-polarmask-half: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polarmask-half

# maskedmerge's 16-bit path on bright samples under a dark mask, where its
# products once overflowed int (UBSan stops there)
FATE_MASKEDMERGE_TESTS = 16bit

FATE_POLAROVERTURE-$(call FILTERFRAMECRC, MASKEDMERGE COLOR FORMAT GEQ, FILE_PROTOCOL) += \
    $(FATE_MASKEDMERGE_TESTS:%=fate-filter-maskedmerge-%)

fate-filter-maskedmerge-16bit: tests/data/filtergraphs/maskedmerge-16bit
fate-filter-maskedmerge-16bit: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/maskedmerge-16bit

FATE_FFMPEG += $(FATE_POLAROVERTURE-yes)
fate-polaroverture: $(FATE_POLAROVERTURE-yes)
