# polaroverture: framecrc of each format family and of the paper's configuration
FATE_POLAROVERTURE_TESTS = paper yuv420p yuv422p10 yuva444p16 gray gbrap expr

FATE_POLAROVERTURE-$(call FILTERFRAMECRC, POLAROVERTURE TESTSRC2 SMPTEHDBARS COLOR FORMAT, FILE_PROTOCOL) += \
    $(FATE_POLAROVERTURE_TESTS:%=fate-filter-polaroverture-%)

fate-filter-polaroverture-paper: tests/data/filtergraphs/polaroverture-paper
fate-filter-polaroverture-paper: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-paper

fate-filter-polaroverture-yuv420p: tests/data/filtergraphs/polaroverture-yuv420p
fate-filter-polaroverture-yuv420p: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuv420p

fate-filter-polaroverture-yuv422p10: tests/data/filtergraphs/polaroverture-yuv422p10
fate-filter-polaroverture-yuv422p10: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuv422p10

fate-filter-polaroverture-yuva444p16: tests/data/filtergraphs/polaroverture-yuva444p16
fate-filter-polaroverture-yuva444p16: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-yuva444p16

fate-filter-polaroverture-gray: tests/data/filtergraphs/polaroverture-gray
fate-filter-polaroverture-gray: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-gray

fate-filter-polaroverture-gbrap: tests/data/filtergraphs/polaroverture-gbrap
fate-filter-polaroverture-gbrap: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-gbrap

fate-filter-polaroverture-expr: tests/data/filtergraphs/polaroverture-expr
fate-filter-polaroverture-expr: CMD = framecrc -/filter_complex $(TARGET_PATH)/tests/data/filtergraphs/polaroverture-expr

FATE_FFMPEG += $(FATE_POLAROVERTURE-yes)
fate-polaroverture: $(FATE_POLAROVERTURE-yes)
