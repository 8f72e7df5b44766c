/* sok3: error codes. Success is 0; every failure leaves the caller's state as it was. */
#ifndef SOK3_STATUS_H
#define SOK3_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sok3_status {
    SOK3_OK = 0,
    SOK3_EINVAL = 1,     /* bad argument (NULL pointer, size too small, unknown name) */
    SOK3_EDOMAIN = 2,    /* argument outside the model's domain (I not decreasing, eps_i = 1, ...) */
    SOK3_ESINGULAR = 3,  /* Cayley pole: det(1 - X^K/2) vanished or changed sign (recoverable) */
    SOK3_ENOCONV = 4,    /* Newton did not converge (recoverable) */
    SOK3_ENONFINITE = 5, /* non-finite input or result */
    SOK3_ESINK = 6,      /* an output sink refused a row (buffer full, write error) */
    SOK3_EBLOWUP = 7     /* the solution blows up in finite time (sok3/exact.h says when) */
} sok3_status;

/* A short, constant description of a status code ("Cayley pole", ...). */
const char *sok3_strerror(int status);

/* Whether a failed step may succeed with a smaller dt: 1 for SOK3_ESINGULAR (the Cayley pole)
 * and SOK3_ENOCONV (Newton did not converge), 0 for every other code, success included. A driver
 * retries or halves dt on these alone, without its own list of codes. */
int sok3_status_recoverable(int status);

#ifdef __cplusplus
}
#endif

#endif /* SOK3_STATUS_H */
