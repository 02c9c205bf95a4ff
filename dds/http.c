/* hillwalk dds/ — the monitor's web page (dds/http.h). */
#include <arpa/inet.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

#include <microhttpd.h>

#include "core/hw.h"
#include "dds/http.h"

struct hw_http {
    struct MHD_Daemon *d;
    pthread_mutex_t mu;
    char *json;
    size_t len;
    long requests;
};

/* The page: polls /state.json, draws with SVG (so the drawing is part of the document). */
static const char PAGE[] =
    "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>hillwalk monitor</title>\n"
    "<style>body{font:14px sans-serif;margin:1em}svg{border:1px solid #ccc;margin:4px}"
    ".dim{color:#666}</style></head>\n<body>\n<h1>hillwalk monitor</h1>\n"
    "<p id=\"status\" class=\"dim\">waiting for /state.json</p>\n"
    "<h2>Walks</h2><div id=\"walks\"></div>\n<h2>Studies</h2><div id=\"studies\"></div>\n"
    "<script>\n"
    "'use strict';\n"
    "const NS='http://www.w3.org/2000/svg';\n"
    "function el(tag,attrs,parent){const e=document.createElementNS(NS,tag);"
    "for(const k in attrs)e.setAttribute(k,attrs[k]);if(parent)parent.appendChild(e);return e;}\n"
    "function num(v,d){return v===null||v===undefined?'-':Number(v).toFixed(d);}\n"
    "/* planar 7-segment skeleton: q = x, y, theta, hip, knee, ankle (left), hip, knee, ankle (right);\n"
    "   each child rotates relative to its parent; at q = 0 the body stands upright */\n"
    "function stick(svg,q){\n"
    "  const s=120,ox=150,oy=230;const P=(x,y)=>(ox+s*x)+','+(oy-s*y);\n"
    "  if(q.length<9){el('text',{x:10,y:20},svg).textContent='no skeleton coordinates';return;}\n"
    "  const x=0,y=q[1],th=q[2];\n"
    "  el('line',{x1:ox+s*x,y1:oy-s*y,x2:ox+s*(x-0.8*Math.sin(th)),y2:oy-s*(y+0.8*Math.cos(th)),"
    "stroke:'#333','stroke-width':4,class:'segment'},svg);\n"
    "  for(let leg=0;leg<2;leg++){\n"
    "    let a=th,px=x,py=y;const pts=[P(px,py)];\n"
    "    for(let j=0;j<2;j++){a+=q[3+3*leg+j];px+=0.5*Math.sin(a);py-=0.5*Math.cos(a);pts.push(P(px,py));}\n"
    "    a+=q[5+3*leg];pts.push(P(px+0.2*Math.cos(a),py+0.2*Math.sin(a)));\n"
    "    el('polyline',{points:pts.join(' '),fill:'none',stroke:leg?'#c33':'#36c','stroke-width':3,"
    "class:'segment'},svg);\n"
    "  }\n"
    "  el('line',{x1:0,y1:oy,x2:300,y2:oy,stroke:'#999'},svg);\n"
    "}\n"
    "function front(svg,pts){\n"
    "  const W=300,H=240,m=30;const ok=pts.filter(p=>p[0]!==null&&p[1]!==null);\n"
    "  const rs=ok.map(p=>p[0]),cs=ok.map(p=>p[1]);\n"
    "  const r0=Math.min(...rs,0),r1=Math.max(...rs,1),c0=Math.min(...cs,0),c1=Math.max(...cs,0.5);\n"
    "  el('line',{x1:m,y1:H-m,x2:W-5,y2:H-m,stroke:'#999'},svg);el('line',{x1:m,y1:5,x2:m,y2:H-m,stroke:'#999'},svg);\n"
    "  el('text',{x:W/2,y:H-8},svg).textContent='R';el('text',{x:2,y:14},svg).textContent='COT';\n"
    "  for(const p of ok)el('circle',{cx:m+(W-m-5)*(p[0]-r0)/(r1-r0||1),cy:H-m-(H-m-5)*(p[1]-c0)/(c1-c0||1),"
    "r:4,fill:'#36c',class:'front-point'},svg);\n"
    "}\n"
    "function show(st){\n"
    "  document.getElementById('status').textContent='domain '+st.domain+', '+num(st.wall,1)+' s';\n"
    "  const W=document.getElementById('walks');W.textContent='';\n"
    "  for(const w of st.walks){const d=document.createElement('div');d.className='walk';W.appendChild(d);\n"
    "    const p=document.createElement('p');d.appendChild(p);\n"
    "    p.textContent='walk '+w.id+': t = '+num(w.t,3)+' s, distance '+num(w.distance,3)+' m, speed '+"
    "num(w.speed,3)+' m/s'+(w.outcome?', '+w.outcome:'');\n"
    "    stick(el('svg',{width:300,height:260},d),w.q);}\n"
    "  const S=document.getElementById('studies');S.textContent='';\n"
    "  for(const s of st.studies){const d=document.createElement('div');d.className='study';S.appendChild(d);\n"
    "    const p=document.createElement('p');d.appendChild(p);\n"
    "    p.textContent='study '+s.id+': generation '+s.generation+', '+s.evaluations+' evaluations, '+"
    "s.walkers+' walkers, front '+s.front.length+' points, best R '+num(s.best_r,4)+', best COT '+"
    "num(s.best_cot,4)+', HV '+num(s.hypervolume,4);\n"
    "    front(el('svg',{width:300,height:240},d),s.front);}\n"
    "}\n"
    "async function poll(){try{const r=await fetch('/state.json',{cache:'no-store'});show(await r.json());}"
    "catch(e){document.getElementById('status').textContent='no monitor: '+e;}setTimeout(poll,200);}\n"
    "poll();\n"
    "</script>\n</body></html>\n";

static enum MHD_Result answer(void *cls, struct MHD_Connection *c, const char *url, const char *method,
                              const char *version, const char *data, size_t *size, void **con_cls)
{
    (void)version;
    (void)data;
    (void)size;
    (void)con_cls;
    hw_http *h = cls;
    struct MHD_Response *r = NULL;
    unsigned status = MHD_HTTP_OK;
    const char *type = "text/html; charset=utf-8";
    if (strcmp(method, "GET") != 0 && strcmp(method, "HEAD") != 0) {
        static const char msg[] = "only GET\n";
        status = MHD_HTTP_METHOD_NOT_ALLOWED;
        type = "text/plain";
        r = MHD_create_response_from_buffer(sizeof msg - 1, (void *)(uintptr_t)msg, MHD_RESPMEM_PERSISTENT);
    } else if (strcmp(url, "/") == 0 || strcmp(url, "/index.html") == 0) {
        r = MHD_create_response_from_buffer(sizeof PAGE - 1, (void *)(uintptr_t)PAGE, MHD_RESPMEM_PERSISTENT);
    } else if (strcmp(url, "/state.json") == 0) {
        pthread_mutex_lock(&h->mu);
        const char *j = h->json ? h->json : "{\"walks\":[],\"studies\":[]}";
        r = MHD_create_response_from_buffer(strlen(j), (void *)(uintptr_t)j, MHD_RESPMEM_MUST_COPY);
        pthread_mutex_unlock(&h->mu);
        type = "application/json";
    } else {
        static const char msg[] = "not found (/ or /state.json)\n";
        status = MHD_HTTP_NOT_FOUND;
        type = "text/plain";
        r = MHD_create_response_from_buffer(sizeof msg - 1, (void *)(uintptr_t)msg, MHD_RESPMEM_PERSISTENT);
    }
    if (!r)
        return MHD_NO;
    MHD_add_response_header(r, "Content-Type", type);
    MHD_add_response_header(r, "Cache-Control", "no-store");
    enum MHD_Result ret = MHD_queue_response(c, status, r);
    MHD_destroy_response(r);
    pthread_mutex_lock(&h->mu);
    h->requests++;
    pthread_mutex_unlock(&h->mu);
    return ret;
}

int hw_http_start(hw_http **out, int port, char *err, size_t n)
{
    *out = NULL;
    if (port < 1 || port > 65535)
        return hw_errorf(err, n, HW_ERR_INVALID, "--http %d: expected a port 1..65535", port);
    hw_http *h = calloc(1, sizeof *h);
    if (!h)
        return hw_errorf(err, n, HW_ERR_NOMEM, "out of memory");
    pthread_mutex_init(&h->mu, NULL);
    struct sockaddr_in sa;
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK); /* 127.0.0.1 only */
    h->d = MHD_start_daemon(MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_ERROR_LOG, (uint16_t)port, NULL,
                            NULL, answer, h, MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&sa,
                            MHD_OPTION_CONNECTION_TIMEOUT, 10u, MHD_OPTION_END);
    if (!h->d) {
        pthread_mutex_destroy(&h->mu);
        free(h);
        return hw_errorf(err, n, HW_ERR_IO, "--http: cannot listen on 127.0.0.1:%d (in use?)", port);
    }
    *out = h;
    return 0;
}

void hw_http_set_json(hw_http *h, const char *json, size_t len)
{
    char *c = malloc(len + 1);
    if (!c)
        return; /* the previous snapshot stays */
    memcpy(c, json, len);
    c[len] = '\0';
    pthread_mutex_lock(&h->mu);
    free(h->json);
    h->json = c;
    h->len = len;
    pthread_mutex_unlock(&h->mu);
}

long hw_http_requests(const hw_http *h)
{
    hw_http *m = (hw_http *)(uintptr_t)h;
    pthread_mutex_lock(&m->mu);
    long r = m->requests;
    pthread_mutex_unlock(&m->mu);
    return r;
}

void hw_http_stop(hw_http *h)
{
    if (!h)
        return;
    MHD_stop_daemon(h->d);
    pthread_mutex_destroy(&h->mu);
    free(h->json);
    free(h);
}
