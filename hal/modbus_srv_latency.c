// The answer-time histogram of hal/modbus_srv.h: fixed buckets (no allocation, O(1) per answer), so
// the board can keep it for its whole run and log its quantiles at exit.
#include "hal/modbus_srv_priv.h" // modbus_srv_latency_add

void modbus_srv_latency_add(modbus_srv_latency *l, uint32_t us) {
    uint32_t b = us / MODBUS_SRV_LATENCY_BUCKET_US;
    l->bucket[b < MODBUS_SRV_LATENCY_BUCKETS ? b : MODBUS_SRV_LATENCY_BUCKETS - 1u]++;
    l->n++;
    l->sum_us += us;
    if (us > l->max_us)
        l->max_us = us;
}

uint32_t modbus_srv_latency_us(const modbus_srv_latency *l, double q) {
    if (l->n == 0u)
        return 0u;
    if (q >= 1.0)
        return l->max_us;
    // The answer of rank q x n rounded (at least the first): q = 0.999 of 1,000 answers is the 999th.
    // Rounded, not raised: 0.99 x 1,000 is 990.0000001 in binary, which must stay the 990th.
    uint64_t rank = (uint64_t)(q * (double)l->n + 0.5);
    if (rank == 0u)
        rank = 1u;
    uint64_t seen = 0;
    for (uint32_t b = 0; b < MODBUS_SRV_LATENCY_BUCKETS; b++) {
        seen += l->bucket[b];
        if (seen >= rank && seen > 0u) {
            uint32_t edge = (b + 1u) * MODBUS_SRV_LATENCY_BUCKET_US;
            if (b + 1u == MODBUS_SRV_LATENCY_BUCKETS || edge > l->max_us)
                return l->max_us; // the last bucket is open-ended; no answer took longer than the max
            return edge;
        }
    }
    return l->max_us;
}
