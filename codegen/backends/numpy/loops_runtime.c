/* The static part of the compiled batch loops (numpy/_loops.c): the kernel table's type and the
 * argument checks. The loops backend includes everything below the "runtime" line verbatim, after
 * <Python.h>, the kernels' header and sg__max_args, with sg__ renamed to the target's prefix__.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <stdint.h>
#include <string.h>

enum { sg__max_args = 16 };
/* -- runtime -- */
typedef void (*sg__loop)(Py_ssize_t n, char *const *p, const Py_ssize_t *s, int single);

typedef struct {
    const char *name;
    int n_in;
    int n_out;
    const char *const *arg_names;
    const Py_ssize_t *sizes;
    sg__loop loop;
} sg__spec;

static PyObject *sg__bad(const sg__spec *k, int i, const char *what, Py_ssize_t a, Py_ssize_t b)
{
    PyErr_Format(PyExc_ValueError, "%s: argument %s: %s (%zd, %zd)", k->name, k->arg_names[i], what,
                 a, b);
    return NULL;
}

/* Check every buffer, then run the loop without the GIL. Nothing is written unless every
 * argument is valid. */
static PyObject *sg__run(const sg__spec *k, PyObject *const *args, Py_ssize_t nargs)
{
    Py_buffer views[sg__max_args];
    char *ptrs[sg__max_args];
    Py_ssize_t steps[sg__max_args];
    const int count = k->n_in + k->n_out;
    PyObject *result = NULL;
    const char *format = NULL;
    Py_ssize_t n, itemsize = 0;
    int got = 0, i;

    if (nargs != 1 + count) {
        PyErr_Format(PyExc_TypeError, "%s takes %d arguments (rows, inputs, outputs), got %zd",
                     k->name, 1 + count, nargs);
        return NULL;
    }
    n = PyNumber_AsSsize_t(args[0], PyExc_OverflowError);
    if (n == -1 && PyErr_Occurred())
        return NULL;
    if (n < 0) {
        PyErr_Format(PyExc_ValueError, "%s: negative row count %zd", k->name, n);
        return NULL;
    }
    for (i = 0; i < count; ++i) {
        const int out = i >= k->n_in;
        Py_buffer *v = &views[i];
        const Py_ssize_t size = k->sizes[i];
        if (PyObject_GetBuffer(args[1 + i], v,
                               PyBUF_STRIDES | PyBUF_FORMAT | (out ? PyBUF_WRITABLE : 0)) != 0)
            goto done;
        ++got;
        if (v->format == NULL || (strcmp(v->format, "d") != 0 && strcmp(v->format, "f") != 0)) {
            PyErr_Format(PyExc_ValueError, "%s: argument %s: format must be 'd' or 'f', got '%s'",
                         k->name, k->arg_names[i], v->format ? v->format : "B");
            goto done;
        }
        if (format == NULL) {
            format = v->format;
            itemsize = v->itemsize;
        } else if (strcmp(format, v->format) != 0) {
            PyErr_Format(PyExc_ValueError, "%s: argument %s: format '%s' differs from '%s'",
                         k->name, k->arg_names[i], v->format, format);
            goto done;
        }
        if (!(v->ndim == 2 && v->shape[1] == size && (v->shape[0] == n || (v->shape[0] == 1 && !out)))) {
            if (n == 1 && PyBuffer_IsContiguous(v, 'C') && v->len == size * itemsize) {
                steps[i] = 0; /* one row as any C-contiguous array of its size: a (4, 4) SE3 */
            } else if (v->ndim != 2) {
                sg__bad(k, i, "needs a 2-D (rows, size) buffer, got ndim and bytes", v->ndim, v->len);
                goto done;
            } else if (v->shape[1] != size) {
                sg__bad(k, i, "needs (rows, size), got size and size needed", v->shape[1], size);
                goto done;
            } else {
                sg__bad(k, i, "needs n rows (or 1 for an input), got rows and n", v->shape[0], n);
                goto done;
            }
        } else if (size > 1 && v->strides[1] != itemsize) {
            sg__bad(k, i, "rows must be contiguous, got element stride and item size", v->strides[1],
                   itemsize);
            goto done;
        } else {
            steps[i] = v->shape[0] == 1 ? 0 : v->strides[0];
            if (out && n > 1 && steps[i] != size * itemsize) {
                sg__bad(k, i, "an output must be C-contiguous, got row stride and row bytes", steps[i],
                       size * itemsize);
                goto done;
            }
        }
        if ((uintptr_t)v->buf % (uintptr_t)itemsize != 0 || steps[i] % itemsize != 0) {
            sg__bad(k, i, "must be aligned, got row stride and item size", steps[i], itemsize);
            goto done;
        }
        ptrs[i] = (char *)v->buf;
    }
    if (n > 0) {
        const int single = strcmp(format, "f") == 0;
        Py_BEGIN_ALLOW_THREADS
        k->loop(n, ptrs, steps, single);
        Py_END_ALLOW_THREADS
    }
    Py_INCREF(Py_None);
    result = Py_None;
done:
    for (i = 0; i < got; ++i)
        PyBuffer_Release(&views[i]);
    return result;
}
