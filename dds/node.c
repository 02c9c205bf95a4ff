/* hillwalk dds/ — the participant, its topics and the QoS by purpose (dds/hillwalk.idl). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/hw.h"
#include "dds/hwdds_internal.h"

double hwdds_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

dds_qos_t *hwdds_qos(hwdds_purpose p)
{
    dds_qos_t *q = dds_create_qos();
    switch (p) {
    case HWDDS_LIVE:
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
        dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
        break;
    case HWDDS_LATEST:
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(200));
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
        dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
        break;
    case HWDDS_FARM:
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
        dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
        dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
        break;
    case HWDDS_PRESENCE:
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
        dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
        dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(HWDDS_LEASE_MS));
        break;
    }
    return q;
}

static int make_topic(hwdds_node *nd, dds_entity_t *t, const dds_topic_descriptor_t *desc,
                      const char *name, hwdds_purpose p, char *err, size_t n)
{
    dds_qos_t *q = hwdds_qos(p);
    *t = dds_create_topic(nd->pp, desc, name, q, NULL);
    dds_delete_qos(q);
    if (*t < 0)
        return hw_errorf(err, n, HW_ERR_IO, "DDS: cannot create topic %s: %s", name,
                         dds_strretcode(*t));
    return 0;
}

int hwdds_node_open(hwdds_node *nd, int domain, int batch, char *err, size_t n)
{
    memset(nd, 0, sizeof *nd);
    if (batch) {
        /* the configuration CYCLONEDDS_URI names, with writes batched until dds_write_flush */
        static const char frag[] = "<CycloneDDS><Domain id=\"any\"><Internal><WriteBatch>true"
                                   "</WriteBatch></Internal></Domain></CycloneDDS>";
        const char *uri = getenv("CYCLONEDDS_URI");
        char cfg[4096];
        snprintf(cfg, sizeof cfg, "%s%s%s", uri && *uri ? uri : "", uri && *uri ? "," : "", frag);
        nd->domain = dds_create_domain(domain < 0 ? 0 : (dds_domainid_t)domain, cfg);
        if (nd->domain < 0)
            nd->domain = 0; /* exists already in this process: its configuration is used */
    }
    nd->pp = dds_create_participant(domain < 0 ? DDS_DOMAIN_DEFAULT : (dds_domainid_t)domain, NULL,
                                    NULL);
    if (nd->pp < 0) {
        int st = hw_errorf(err, n, HW_ERR_IO,
                           "DDS: cannot join domain %d: %s (check CYCLONEDDS_URI and the network "
                           "interface it names)",
                           domain, dds_strretcode(nd->pp));
        nd->pp = 0;
        return st;
    }
    int st = 0;
    if ((st = make_topic(nd, &nd->live, &hwdds_LiveState_desc, HWDDS_TOPIC_LIVE, HWDDS_LIVE, err,
                         n)) != 0 ||
        (st = make_topic(nd, &nd->summary, &hwdds_RunSummary_desc, HWDDS_TOPIC_SUMMARY,
                         HWDDS_LATEST, err, n)) != 0 ||
        (st = make_topic(nd, &nd->progress, &hwdds_StudyProgress_desc, HWDDS_TOPIC_PROGRESS,
                         HWDDS_LATEST, err, n)) != 0 ||
        (st = make_topic(nd, &nd->problem, &hwdds_FarmProblem_desc, HWDDS_TOPIC_PROBLEM,
                         HWDDS_LATEST, err, n)) != 0 ||
        (st = make_topic(nd, &nd->join, &hwdds_FarmJoin_desc, HWDDS_TOPIC_JOIN, HWDDS_PRESENCE,
                         err, n)) != 0 ||
        (st = make_topic(nd, &nd->task, &hwdds_FarmTask_desc, HWDDS_TOPIC_TASK, HWDDS_FARM, err,
                         n)) != 0 ||
        (st = make_topic(nd, &nd->result, &hwdds_FarmResult_desc, HWDDS_TOPIC_RESULT, HWDDS_FARM,
                         err, n)) != 0) {
        hwdds_node_close(nd);
        return st;
    }
    return 0;
}

void hwdds_node_close(hwdds_node *nd)
{
    if (nd->pp > 0)
        dds_delete(nd->pp);
    if (nd->domain > 0)
        dds_delete(nd->domain);
    memset(nd, 0, sizeof *nd);
}
