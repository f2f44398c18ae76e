# polaroverture_opencl in the system's ffmpeg, through the drop-in: the
# CPU filter's frames and the errors, as tests/integration/opencl.sh checks
# them on this project's build
FFMPEG=$SYSTEM/bin/ffmpeg
DROP_IN=yes
. "$TOP/tests/integration/opencl.sh"
