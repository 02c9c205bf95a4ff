/* hillwalk dds/ — the monitor's web page (`monitor --http PORT`): a libmicrohttpd server bound to
 * 127.0.0.1 only, in its own thread, serving
 *   /            a page that polls /state.json five times a second and draws each walk's stick
 *                figure (the 7-segment planar skeleton's coordinates x, y, theta, then hip, knee,
 *                ankle of each leg) and each study's front as (R, COT) points
 *   /state.json  the monitor's latest snapshot of the domain, as the monitor last set it
 * Only the monitor uses it (dds/monitor.c); nothing here touches DDS. */
#ifndef HW_DDS_HTTP_H
#define HW_DDS_HTTP_H

#include <stddef.h>

typedef struct hw_http hw_http;

/* Listen on 127.0.0.1:port (1..65535).  0 and *out, or HW_ERR_IO / HW_ERR_NOMEM with the reason. */
int hw_http_start(hw_http **out, int port, char *err, size_t n);
/* Replace the JSON served at /state.json (copied). */
void hw_http_set_json(hw_http *h, const char *json, size_t len);
/* Requests answered so far. */
long hw_http_requests(const hw_http *h);
/* Stop the server and free it (NULL-safe). */
void hw_http_stop(hw_http *h);

#endif
