// Shared between the hal/modbus_srv_*.c files only: answering one received frame.
#ifndef HAL_MODBUS_SRV_PRIV_H
#define HAL_MODBUS_SRV_PRIV_H

#include <stdbool.h>    // bool
#include <stdint.h>     // uint8_t
#include "hal/modbus_srv.h" // modbus_srv

// Empties s for a transport: no sockets, every client slot free, the handler copied, TCP clients
// dropped after 60 s of silence (idle_ms; RTU has no clients to drop and ignores it), clients_max 16.
void modbus_srv_init(modbus_srv *s, const modbus_srv_handler *h, bool rtu);

// Pre-parses the frame q[0..len) just received on s->mb, calls the handler and sends the answer.
// @retval 1   answered (data or exception)
// @retval 0   nothing to answer (RTU broadcast)
// @retval -1  the frame is malformed beyond answering, or the reply could not be sent: drop the client
int modbus_srv_answer(modbus_srv *s, const uint8_t *q, int len);

// Closes TCP client slot i (or forgets the RTU line's slot), counting and logging why.
void modbus_srv_client_drop(modbus_srv *s, unsigned i, const char *why);

// TCP: serves client slot i if a whole ADU is buffered (see modbus_srv.h, "Robustness").
// @retval 1 answered, 0 nothing answered (waiting, discarded, or the client dropped)
int modbus_srv_tcp_serve(modbus_srv *s, unsigned i, uint64_t now_us);

// Counts one answer that took us (see modbus_srv_latency).
void modbus_srv_latency_add(modbus_srv_latency *l, uint32_t us);

// Byte timeout for every context. TCP reads only whole buffered ADUs, so it never waits there; on RTU
// it is how long a half frame may stall the loop.
#define MODBUS_SRV_BYTE_TIMEOUT_US 30000u

#endif
