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
    SOK3_ESINGULAR = 3,  /* Cayley pole: det(1 - X^K/2) vanished or changed sign (recoverable: smaller dt) */
    SOK3_ENOCONV = 4,    /* Newton did not converge (recoverable: smaller dt) */
    SOK3_ENONFINITE = 5, /* non-finite input or result */
    SOK3_ESINK = 6       /* an output sink refused a row (buffer full, write error) */
} sok3_status;

/* A short, constant description of a status code ("Cayley pole", ...). */
const char *sok3_strerror(int status);

#ifdef __cplusplus
}
#endif

#endif /* SOK3_STATUS_H */
