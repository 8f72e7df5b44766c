/* libsok3: the status strings and classes (sok3/status.h). */
#include "sok3/status.h"

const char *sok3_strerror(int status)
{
    switch (status) {
    case SOK3_OK: return "success";
    case SOK3_EINVAL: return "invalid argument";
    case SOK3_EDOMAIN: return "argument outside the model's domain";
    case SOK3_ESINGULAR: return "Cayley pole: det(1 - X^K/2) vanished or changed sign";
    case SOK3_ENOCONV: return "Newton iteration did not converge";
    case SOK3_ENONFINITE: return "non-finite value";
    case SOK3_ESINK: return "the output sink refused a row";
    case SOK3_EBLOWUP: return "the solution blows up in finite time";
    default: return "unknown status";
    }
}

int sok3_status_recoverable(int status) { return status == SOK3_ESINGULAR || status == SOK3_ENOCONV; }
