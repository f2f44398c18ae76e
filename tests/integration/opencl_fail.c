/*
 * An LD_PRELOAD shim for opencl.sh: fails one enqueue of a command and logs
 * what follows on that command queue, so that the test sees whether the
 * filter finished the queue before freeing the frames the queued commands
 * use.
 *
 *   PO_CL_FAIL="clEnqueueNDRangeKernel 2"  the 2nd such call fails
 *                                          (CL_OUT_OF_RESOURCES)
 *   PO_CL_LOG=FILE                         one line per call on that queue
 *                                          from the failure on: "fail",
 *                                          "finish", "release" or the
 *                                          name of an enqueue
 */
#define CL_TARGET_OPENCL_VERSION 120
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <CL/cl.h>

static cl_command_queue failed;     ///< the queue of the failed call

#define REAL(name) ((__typeof__(&name))dlsym(RTLD_NEXT, #name))

static void note(cl_command_queue queue, const char *what)
{
    const char *path = getenv("PO_CL_LOG");
    FILE *log;

    if (!failed || queue != failed || !path || !(log = fopen(path, "a")))
        return;
    fprintf(log, "%s\n", what);
    fclose(log);
}

/** Whether this call of name is the one PO_CL_FAIL names. */
static int to_fail(cl_command_queue queue, const char *name, int *calls)
{
    const char *spec = getenv("PO_CL_FAIL");
    size_t len = strlen(name);

    note(queue, name);
    if (failed || !spec || strncmp(spec, name, len) || spec[len] != ' ' ||
        ++*calls != atoi(spec + len + 1))
        return 0;
    failed = queue;
    note(queue, "fail");
    return 1;
}

/* an enqueue's body: it fails if it is the call PO_CL_FAIL names */
#define ENQUEUE(name, ...) do {                                 \
        static int calls;                                       \
        if (to_fail(queue, #name, &calls))                      \
            return CL_OUT_OF_RESOURCES;                         \
        return REAL(name)(queue, __VA_ARGS__);                  \
    } while (0)

cl_int clEnqueueNDRangeKernel(cl_command_queue queue, cl_kernel kernel,
                              cl_uint dims, const size_t *offset,
                              const size_t *global, const size_t *local,
                              cl_uint nb_events, const cl_event *events,
                              cl_event *event)
{
    ENQUEUE(clEnqueueNDRangeKernel, kernel, dims, offset, global, local,
            nb_events, events, event);
}

cl_int clEnqueueCopyImage(cl_command_queue queue, cl_mem src, cl_mem dst,
                          const size_t *src_origin, const size_t *dst_origin,
                          const size_t *region, cl_uint nb_events,
                          const cl_event *events, cl_event *event)
{
    ENQUEUE(clEnqueueCopyImage, src, dst, src_origin, dst_origin, region,
            nb_events, events, event);
}

cl_int clEnqueueWriteBuffer(cl_command_queue queue, cl_mem buffer,
                            cl_bool blocking, size_t offset, size_t size,
                            const void *ptr, cl_uint nb_events,
                            const cl_event *events, cl_event *event)
{
    ENQUEUE(clEnqueueWriteBuffer, buffer, blocking, offset, size, ptr,
            nb_events, events, event);
}

cl_int clFinish(cl_command_queue queue)
{
    note(queue, "finish");
    return REAL(clFinish)(queue);
}

cl_int clReleaseCommandQueue(cl_command_queue queue)
{
    note(queue, "release");
    return REAL(clReleaseCommandQueue)(queue);
}
