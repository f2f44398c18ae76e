# polaroverture: builds FFmpeg with the filter registered, runs its tests.
# ./configure writes config.mak; "make" runs it with defaults if it is missing.

-include config.mak

FFMPEG_VERSION ?= 9.0.2
# the directory of patches/ that registers the filter (tools/patch-set)
FFMPEG_PATCHES ?= ffmpeg-8.0+
PROFILE        ?= full
PREFIX         ?= /usr/local
BUILDDIR       ?= build

TREE    := $(BUILDDIR)/ffmpeg
BIN     := $(BUILDDIR)/bin
STAMP   := $(BUILDDIR)/stamp
FFMPEG  := $(BIN)/ffmpeg
FFPROBE := $(BIN)/ffprobe
ZMQSEND := $(BIN)/zmqsend
PATCHES := $(sort $(wildcard patches/$(FFMPEG_PATCHES)/*.patch))
NPROC   := $(shell nproc 2>/dev/null || echo 2)

# Everything of ours that goes into FFmpeg's tree, at the same relative path.
TREE_FILES := $(wildcard libavfilter/*.c libavfilter/*.h libavfilter/x86/*.c \
                         libavfilter/x86/*.h libavfilter/x86/*.asm \
                         libavfilter/x86/Makefile libavfilter/opencl/*.cl) \
              tests/fate/polaroverture.mak tests/checkasm/vf_polaroverture.c \
              $(wildcard tests/ref/fate/filter-polar* tests/filtergraphs/polar* \
                         tests/ref/fate/filter-maskedmerge-* tests/filtergraphs/maskedmerge-*) \
              doc/polaroverture.texi doc/polarmask.texi doc/polarswitch.texi \
              doc/polaroverture_opencl.texi

# The test-only profiles leave out debug information: a fifth of the
# compile time of a -O3 object here (the sanitized objects of check-asan
# and the default build keep it).
MINIMAL_FLAGS := --disable-everything --disable-doc --disable-network --disable-debug \
    --disable-autodetect --enable-zlib --enable-libzmq --enable-opencl --disable-ffplay \
    --enable-filter=polaroverture,polaroverture_opencl,hwupload,hwdownload,polarmask,polarswitch,xfade,format,scale,fps,setpts,settb,trim,loop,tile,split,sendcmd,null,nullsink,palettegen,paletteuse,drawbox,testsrc,testsrc2,color,smptehdbars,mandelbrot,nullsrc,pad,crop,hstack,vstack,overlay,concat,setsar,fade,maskedmerge,geq,zmq,showinfo,hflip,vflip,transpose,negate,lut,select,aformat,apad,anull,aresample,atrim,asetpts,acrossfade,anullsrc,sine,aevalsrc,amix,asplit,copy \
    --enable-encoder=rawvideo,png,gif,apng,mpeg4,pcm_s16le,wrapped_avframe,aac,pgm \
    --enable-decoder=rawvideo,png,gif,apng,mpeg4,pcm_s16le,aac,h264,mjpeg,wrapped_avframe,pgm \
    --enable-muxer=mp4,mov,image2,framecrc,framemd5,rawvideo,null,gif,apng,wav \
    --enable-demuxer=mov,image2,rawvideo,gif,apng,wav,concat \
    --enable-parser=png,mpeg4video,h264,aac,mjpeg,gif \
    --enable-protocol=file,pipe --enable-indev=lavfi

# The default: every native component (codecs, formats, filters, protocols,
# network included) and the external libraries that real pipelines meet.
# libx264 and libx265 make it a GPL build. --disable-autodetect keeps it the
# same on every machine: only what is listed (and installed by
# tools/install-deps) is linked.
# The hardware paths of a GPU pipeline around polaroverture_opencl: VAAPI,
# DRM, QSV, and CUDA, NVDEC and NVENC, which load NVIDIA's driver at run
# time. FFmpeg 5.1 has QSV through the Media SDK (oneVPL came in 6.0) and
# drawtext without harfbuzz (6.1).
FFMPEG_5 := $(filter 5.%,$(FFMPEG_VERSION))
FULL_FLAGS := --disable-doc --disable-autodetect --disable-ffplay --enable-gpl \
    --enable-zlib --enable-libzmq --enable-opencl --enable-libx264 --enable-libx265 --enable-libvpx \
    --enable-libdav1d --enable-libmp3lame --enable-libopus --enable-libvorbis \
    --enable-libwebp --enable-libfreetype --enable-libfontconfig \
    --enable-libfribidi --enable-libsrt --enable-librist \
    --enable-vaapi --enable-libdrm --enable-ffnvcodec --enable-cuda --enable-cuvid --enable-nvdec --enable-nvenc \
    $(if $(FFMPEG_5),--enable-libmfx,--enable-libvpl --enable-libharfbuzz)

# CUDA, NVDEC and NVENC need only FFmpeg's nv-codec-headers. FFmpeg 7.1
# and later want newer ones than Debian 12's (11.1.5.2, which FFmpeg 5.1
# needs: 12.1 dropped its presets), so the full profile installs trixie's
# into the build directory.
NVCODEC_VERSION := 12.1.14.0-1
NVCODEC_SHA256  := 0ca1a0c85b149646fa6ce4d600584507fdccf5a23d58e668d8701e89cee0c3fb
DEPS_PREFIX     := $(abspath $(BUILDDIR))/deps

# only what the FATE tests and checkasm need (make check-upstream, check-arch)
FATE_FLAGS := --disable-everything --disable-doc --disable-network --disable-debug --disable-autodetect \
    --disable-ffplay --disable-ffprobe \
    --enable-filter=polaroverture,polarmask,polarswitch,maskedmerge,geq,testsrc2,smptehdbars,color,format,scale \
    --enable-filter=sendcmd,split,negate,lut,hflip,trim,aevalsrc,aresample,aformat \
    --enable-encoder=rawvideo,pcm_s16le --enable-muxer=framecrc \
    --enable-protocol=file,pipe

# the libraries alone, for the fuzzer: nothing else is linked into it
# (LIBS_FILTERS first: := expands it here)
LIBS_FILTERS ?= polaroverture,polarswitch
FUZZ_FLAGS := --disable-everything --disable-programs --disable-doc --disable-network \
    --disable-autodetect --disable-avcodec --disable-avformat --disable-avdevice \
    --disable-swresample --disable-swscale --enable-filter=$(LIBS_FILTERS)

FFMPEG_CC      ?= gcc
FFMPEG_TARGETS ?= ffmpeg ffprobe
# zmqsend sends the zmq filter its commands (a live start)
ifneq ($(PROFILE),fuzz)
FFMPEG_TARGETS += tools/zmqsend
endif
ifeq ($(PROFILE),full)
FFMPEG_FLAGS := $(FULL_FLAGS)
ifeq ($(FFMPEG_5),)
CONFIGURE_DEPS := $(STAMP)/nv-codec-headers-$(NVCODEC_VERSION)
CONFIGURE_ENV  := PKG_CONFIG_PATH=$(DEPS_PREFIX)/lib/pkgconfig$${PKG_CONFIG_PATH:+:$$PKG_CONFIG_PATH}
endif
else ifeq ($(PROFILE),fuzz)
FFMPEG_FLAGS := $(FUZZ_FLAGS)
else ifeq ($(PROFILE),fate)
FFMPEG_FLAGS := $(FATE_FLAGS)
else
FFMPEG_FLAGS := $(MINIMAL_FLAGS)
endif
# No --prefix for FFmpeg: it only names where FFmpeg would look for presets,
# which are not installed, and "make install PREFIX=..." must not rebuild it.
FFMPEG_FLAGS += $(EXTRA_FFMPEG_FLAGS)
ifneq ($(CCACHE),)
FFMPEG_FLAGS += --cc="$(CCACHE) $(FFMPEG_CC)"
# cache hits across clones: the tree is built in place with relative paths
export CCACHE_NOHASHDIR := 1
export CCACHE_BASEDIR := $(CURDIR)
else
FFMPEG_FLAGS += --cc=$(FFMPEG_CC)
endif

.PHONY: all ffmpeg check check-unit check-fate check-integration check-versions \
        demo doc install upstream-patch upstream-bench check-upstream clean distclean help

all: ffmpeg

config.mak:
	./configure

# --- the FFmpeg tree: unpack, patch, copy our files in, configure, build ---

SOURCE_ID := $(FFMPEG_VERSION) $(FFMPEG_PATCHES) $(FFMPEG_TARBALL) $(FFMPEG_SOURCE)

# Unpack again only when the source or the patches change.
$(STAMP)/source: FORCE
	@mkdir -p $(STAMP)
	@echo '$(SOURCE_ID)' | cmp -s - $@ || echo '$(SOURCE_ID)' > $@

$(STAMP)/patched: $(PATCHES) tools/register-checkasm $(STAMP)/source
	rm -rf $(TREE) $(TREE).tmp $(STAMP)/configured $(STAMP)/flags
	mkdir -p $(TREE).tmp
ifneq ($(FFMPEG_SOURCE),)
	tar -C $(FFMPEG_SOURCE) --exclude=.git -cf - . | tar -C $(TREE).tmp -xf -
else
	tar -C $(TREE).tmp --strip-components=1 --no-same-owner -xf $(FFMPEG_TARBALL)
endif
	for p in $(PATCHES); do patch -d $(TREE).tmp -p1 -s < $$p || exit 1; done
	tools/register-checkasm $(TREE).tmp
	mv $(TREE).tmp $(TREE)
	touch $@

$(TREE)/%: % | $(STAMP)/patched
	@mkdir -p $(@D)
	cp $< $@

# Reconfigure only when the flags change, so that editing a source only
# rebuilds its object.
$(STAMP)/flags: FORCE | $(STAMP)/patched
	@echo '$(FFMPEG_FLAGS)' | cmp -s - $@ || echo '$(FFMPEG_FLAGS)' > $@

# Other flags: objects of the old configuration go first (FFmpeg's
# dependencies do not make assembly objects follow a new config.asm).
$(STAMP)/configured: $(STAMP)/flags $(STAMP)/patched $(CONFIGURE_DEPS)
	find $(TREE) \( -name '*.o' -o -name '*.a' -o -name '*.d' -o -name '*.so*' \) -type f -delete
	cd $(TREE) && $(CONFIGURE_ENV) ./configure $(FFMPEG_FLAGS)
	touch $@

# (DESTDIR= : "make install DESTDIR=..." is not meant for them)
$(STAMP)/nv-codec-headers-$(NVCODEC_VERSION):
	@mkdir -p $(STAMP)
	tarball=$$(tools/fetch-ffmpeg --orig nv-codec-headers=$(NVCODEC_VERSION) $(NVCODEC_SHA256)) && \
	rm -rf $(BUILDDIR)/nv-codec-headers $(DEPS_PREFIX)/include/ffnvcodec && \
	mkdir -p $(BUILDDIR)/nv-codec-headers && \
	tar -C $(BUILDDIR)/nv-codec-headers --strip-components=1 --no-same-owner -xf $$tarball && \
	$(MAKE) --no-print-directory -C $(BUILDDIR)/nv-codec-headers PREFIX=$(DEPS_PREFIX) DESTDIR= install
	touch $@

ffmpeg: $(STAMP)/configured $(addprefix $(TREE)/,$(TREE_FILES))
	$(MAKE) -C $(TREE) -j$(NPROC) $(FFMPEG_TARGETS)
	@mkdir -p $(BIN)
	@for p in ffmpeg ffprobe tools/zmqsend; do b=$(BIN)/$${p#tools/}; \
	    [ ! -f $(TREE)/$$p ] || cmp -s $(TREE)/$$p $$b || cp $(TREE)/$$p $$b; done

FORCE:

# --- tests ---

# the system tests (make system) run where it can: on a Debian-based system;
# set before the rule, whose prerequisites are expanded where it stands
SYSTEM_TESTS ?= $(if $(shell command -v dpkg-query 2>/dev/null),yes,no)
check: ffmpeg $(if $(filter yes,$(SYSTEM_TESTS)),system)
	@tests/run-tests $(BUILDDIR) unit fate integration $(if $(filter yes,$(SYSTEM_TESTS)),system)

check-unit check-fate check-integration: ffmpeg
	@tests/run-tests $(BUILDDIR) $(@:check-%=%)

CHECK_VERSIONS ?= 8.1.2 7.1.5 5.1.9
check-versions:
	@for v in $(CHECK_VERSIONS); do \
	    tarball=$$(tools/fetch-ffmpeg $$v) || exit 1; \
	    set=$$(tools/patch-set $$v) || exit 1; \
	    $(MAKE) --no-print-directory ffmpeg BUILDDIR=build/$$v FFMPEG_VERSION=$$v \
	        FFMPEG_PATCHES=$$set FFMPEG_TARBALL=$$tarball FFMPEG_SOURCE= PROFILE=minimal || exit 1; \
	done
	@tests/run-tests "$(addprefix build/,$(CHECK_VERSIONS))" unit fate core

# --- demo, install, upstream patch ---

demo: ffmpeg
	@tools/demo $(BUILDDIR) "$(A)" "$(B)"

# FFmpeg's own filter manual and its HTML page, with polaroverture in them
MANPAGE := $(TREE)/doc/ffmpeg-filters.1
doc: ffmpeg
	$(MAKE) -C $(TREE) doc/ffmpeg-filters.1 doc/ffmpeg-filters.html
	@mkdir -p $(BUILDDIR)/doc
	cp $(MANPAGE) $(TREE)/doc/ffmpeg-filters.html $(BUILDDIR)/doc/
	@echo "doc: wrote $(BUILDDIR)/doc/ffmpeg-filters.1 and $(BUILDDIR)/doc/ffmpeg-filters.html"

install: ffmpeg doc
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 $(FFMPEG) $(FFPROBE) $(ZMQSEND) tools/polaroverture-slideshow $(DESTDIR)$(PREFIX)/bin/
	install -m 644 $(MANPAGE) $(DESTDIR)$(PREFIX)/share/man/man1/

upstream-patch: $(STAMP)/patched $(addprefix $(TREE)/,$(TREE_FILES))
	@tools/upstream-patch $(BUILDDIR) $(FFMPEG_VERSION) "$(FFMPEG_TARBALL)" "$(FFMPEG_SOURCE)" "$(FFMPEG_PATCHES)"

# the checkasm --bench numbers that the x86 patch's message quotes, measured
# on this machine (a file of the repository: the series is the same on
# every machine that makes it)
upstream-bench: ffmpeg
	$(MAKE) -C $(TREE) tests/checkasm/checkasm
	@tools/upstream-bench $(TREE) tools/upstream-checkasm-bench.txt

# the series applied to a pristine tree patch by patch, each built and
# tested there, patcheck over it
check-upstream: upstream-patch
	@FATE_FLAGS="$(FATE_FLAGS)" tools/check-upstream $(BUILDDIR) $(FFMPEG_VERSION) "$(FFMPEG_TARBALL)" "$(FFMPEG_SOURCE)" "$(CCACHE)"

clean:
	rm -rf $(BUILDDIR) demo

distclean: clean
	rm -f config.mak

help:
	@echo "make                 build $(FFMPEG) and $(FFPROBE) with polaroverture (make ffmpeg: the same)"
	@echo "make check           unit, FATE and integration tests (make check-unit, check-fate,"
	@echo "                     check-integration: one group; T=GLOB: the tests of that name)"
	@echo "make check-versions  FFmpeg $(CHECK_VERSIONS) too: unit, FATE, checkasm, core integration tests"
	@echo "make check-arch      FATE, checkasm and the unit tests on x86-32, aarch64 (qemu-user) and clang"
	@echo "make check-asan      the whole suite, ASan and UBSan in this project's code ($(ASAN_BUILDDIR))"
	@echo "make check-valgrind  a subset under valgrind"
	@echo "make fuzz            the libFuzzer harness ($(FUZZ_BUILDDIR)); make fuzz-run runs it $(FUZZ_TIME) s"
	@echo "make check-alone     polarmask and polarswitch linked and run without polaroverture"
	@echo "make system         a drop-in libavfilter for the installed FFmpeg ($(SYSTEM_BUILDDIR)/lib)"
	@echo "                     and wrappers that run the system's programs with it ($(SYSTEM_BUILDDIR)/bin)"
	@echo "make install-system  that library in $(SYSTEM_LIBDIR), wrappers $(PREFIX)/bin/polaroverture-ffmpeg, ..."
	@echo "make uninstall-system  remove exactly what install-system installed"
	@echo "make demo [A=file B=file]  render demo/polaroverture.{mp4,gif} and demo/paper-frames.png"
	@echo "make gallery         the README's pictures (doc/images), from built-in sources"
	@echo "make doc             the ffmpeg-filters man page and HTML page, with polaroverture"
	@echo "make install         install ffmpeg, ffprobe, zmqsend, the man page and polaroverture-slideshow under PREFIX=$(PREFIX)"
	@echo "make bench           the benchmark table (make bench-doc saves it to doc/benchmarks.md)"
	@echo "make bench-opencl    polaroverture_opencl's table, on the first OpenCL device"
	@echo "make upstream-patch  the git am-able series against FFmpeg $(FFMPEG_VERSION) ($(BUILDDIR)/upstream)"
	@echo "make check-upstream  the series applied to a pristine FFmpeg $(FFMPEG_VERSION) patch by patch, each"
	@echo "                     built and tested; patcheck"
	@echo "make upstream-bench  measure the checkasm --bench numbers of the x86 patch's message"
	@echo "make clean           remove $(BUILDDIR) and demo/ (make distclean: config.mak too)"

# --- the system's FFmpeg: a drop-in libavfilter with polaroverture ---

.PHONY: system install-system uninstall-system
SYSTEM_BUILDDIR := build/system
SYSTEM_LIBDIR    = $(PREFIX)/lib/polaroverture

system:
	@tools/system-ffmpeg build $(SYSTEM_BUILDDIR)

install-system: system
	@DESTDIR="$(DESTDIR)" tools/system-ffmpeg install $(SYSTEM_BUILDDIR) $(SYSTEM_LIBDIR) $(PREFIX)/bin polaroverture-

uninstall-system:
	@DESTDIR="$(DESTDIR)" tools/system-ffmpeg uninstall $(SYSTEM_LIBDIR) $(PREFIX)/bin polaroverture-

# --- benchmarks (not tests: they print a table and assert nothing) ---

.PHONY: bench bench-doc
bench: ffmpeg
	@tools/bench/run-bench $(BUILDDIR)

bench-doc: ffmpeg
	@tools/bench/run-bench $(BUILDDIR) doc/benchmarks.md

# polaroverture_opencl against the CPU filter and xfade_opencl, on the first
# OpenCL device
.PHONY: bench-opencl
bench-opencl: ffmpeg
	@tools/bench/run-bench --opencl $(BUILDDIR)

# --- other architectures and compilers: FATE, checkasm and the unit tests ---

# x86-32 (x87 arithmetic) and aarch64 (the C kernels) run under qemu-user,
# which also runs x86-32 where the kernel cannot (tools/install-deps
# installs the compilers, qemu and their libcheck)
.PHONY: check-arch
ARCHES ?= x86-32 aarch64 clang
ARCH_CC_x86-32     := gcc
ARCH_FLAGS_x86-32  := --arch=x86_32 --target-os=linux --enable-cross-compile \
    --extra-cflags=-m32 --extra-ldflags=-m32 --target-exec=qemu-i386
ARCH_CC_aarch64    := aarch64-linux-gnu-gcc
# run with Debian's multiarch libc6:arm64: with -L /usr/aarch64-linux-gnu,
# the loader of the cross libc would load libc6:arm64's libc, and hang
ARCH_FLAGS_aarch64 := --arch=aarch64 --target-os=linux --enable-cross-compile \
    --cross-prefix=aarch64-linux-gnu- --target-exec=qemu-aarch64
ARCH_CC_clang      := clang
ARCH_FLAGS_clang   :=
check-arch:
	@$(foreach a,$(ARCHES),$(MAKE) --no-print-directory ffmpeg BUILDDIR=build/arch-$(a) \
	    PROFILE=fate FFMPEG_TARGETS=ffmpeg FFMPEG_CC=$(ARCH_CC_$(a)) \
	    EXTRA_FFMPEG_FLAGS='$(ARCH_FLAGS_$(a))' || exit 1;)
	@tests/run-tests "$(ARCHES:%=build/arch-%)" unit fate

# --- sanitizers: the whole suite with ASan and UBSan in this project's code ---

# a copy of the default build, this project's code compiled again with them
# (tools/sanitized-tree)
.PHONY: check-asan
ASAN_BUILDDIR := build/asan
SANITIZE := -fsanitize=address -fsanitize=undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
check-asan: ffmpeg
	@tools/sanitized-tree $(TREE) $(ASAN_BUILDDIR) "$(SANITIZE)" "$(FFMPEG_TARGETS)" $(filter %.c,$(TREE_FILES))
	@tests/run-tests $(ASAN_BUILDDIR) unit fate integration

.PHONY: check-valgrind
check-valgrind: ffmpeg
	@tests/run-tests $(BUILDDIR) valgrind

# --- fuzzing: libFuzzer with ASan and UBSan on the libraries alone ---

.PHONY: fuzz fuzz-run
FUZZ_BUILDDIR := build/fuzz
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_TIME ?= 60
fuzz:
	@$(MAKE) --no-print-directory ffmpeg BUILDDIR=$(FUZZ_BUILDDIR) PROFILE=fuzz FFMPEG_CC=clang \
	    FFMPEG_TARGETS="libavutil/libavutil.a libavfilter/libavfilter.a" \
	    EXTRA_FFMPEG_FLAGS="--extra-cflags=-fsanitize=fuzzer-no-link --extra-cflags=-fsanitize=address,undefined --extra-cflags=-DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION --extra-ldflags=-fsanitize=address,undefined"
	clang -g -O1 -fsanitize=fuzzer $(FUZZ_SAN) -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION -I$(FUZZ_BUILDDIR)/ffmpeg \
	    -o $(FUZZ_BUILDDIR)/fuzz_polaroverture tests/fuzz/fuzz_polaroverture.c \
	    $(FUZZ_BUILDDIR)/ffmpeg/libavfilter/libavfilter.a $(FUZZ_BUILDDIR)/ffmpeg/libavutil/libavutil.a -lm -pthread

# polarmask and polarswitch without polaroverture, whose objects they share:
# every other configuration has all three
.PHONY: check-alone
ALONE_BUILDDIR := build/alone
check-alone:
	@$(MAKE) --no-print-directory ffmpeg BUILDDIR=$(ALONE_BUILDDIR) PROFILE=fuzz \
	    LIBS_FILTERS=polarmask,polarswitch FFMPEG_TARGETS="libavutil/libavutil.a libavfilter/libavfilter.a"
	@if $(FFMPEG_CC) -I$(ALONE_BUILDDIR)/ffmpeg -o $(ALONE_BUILDDIR)/filters_alone tests/integration/filters_alone.c \
	    $(ALONE_BUILDDIR)/ffmpeg/libavfilter/libavfilter.a $(ALONE_BUILDDIR)/ffmpeg/libavutil/libavutil.a -lm -pthread; then \
	    $(ALONE_BUILDDIR)/filters_alone; \
	else echo "not ok - polarmask and polarswitch link without polaroverture"; echo "0 passed, 1 failed"; exit 1; fi

# the regressions once each, then $(FUZZ_TIME) s of fuzzing from the seeds
fuzz-run: fuzz
	@tests/fuzz/run $(FUZZ_BUILDDIR) $(FUZZ_TIME)

.PHONY: gallery
gallery: ffmpeg
	@tools/gallery $(BUILDDIR)
