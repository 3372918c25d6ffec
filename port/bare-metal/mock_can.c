/* SPDX-License-Identifier: MIT */
#include "mock_can.h"

#include <stdio.h>

#include "golden_scenario.h"
#include "tire_can.h"
#include "tire_port.h"

#define QUEUE 16U

static uint32_t now;
static uint32_t tick;
static uint32_t next_row;
static const char *tx_tag = "";
static tire_can_frame_t queue[QUEUE];
static uint32_t q_len;
static uint8_t counters[4][2];

void mock_can_reset(const char *tag, uint32_t tick_ms)
{
    now = 0U;
    tick = tick_ms;
    next_row = 0U;
    q_len = 0U;
    tx_tag = tag;
    for (uint32_t w = 0U; w < 4U; w++) {
        counters[w][0] = 0U;
        counters[w][1] = 0U;
    }
}

uint32_t mock_can_now(void)
{
    return now;
}

uint32_t mock_can_tick_ms(void)
{
    return tick;
}

static void push(tire_msg_t msg, uint32_t wheel, const uint32_t *raw)
{
    tire_can_ids_t ids;
    tire_can_ids_default(&ids);
    ids.source_address = 0x27U; /* the vehicle */
    if (q_len < QUEUE) {
        tire_can_frame_t *f = &queue[q_len++];
        f->id = (uint32_t)tire_can_id(&ids, msg, wheel);
        f->extended = true;
        f->dlc = TIRE_CAN_DLC;
        (void)tire_can_pack_raw(&ids, msg, wheel, counters[wheel][msg == TIRE_MSG_WHEEL_AUX]++, 0xFU, raw, f->data);
#ifdef MOCK_CAN_LOG_RX
        /* the vehicle's frames as a candump -L log, for tirenode --replay */
        printf("rx %s (%lu.%03lu000) vcan0 %08lX#", tx_tag, (unsigned long)(now / 1000U), (unsigned long)(now % 1000U),
               (unsigned long)f->id);
        for (uint32_t k = 0U; k < f->dlc; k++) {
            printf("%02X", f->data[k]);
        }
        printf("\n");
#endif
    }
}

void mock_can_tick(void)
{
    now += tick;
    while (next_row < GOLDEN_ROWS && golden_rows[next_row].tick <= now) {
        const golden_row_t *r = &golden_rows[next_row++];
        const uint32_t state[3] = {r->omega, r->v, r->load};
        const uint32_t aux[2] = {0xFF00U, r->pressure}; /* no drive torque: "not available" */
        push(TIRE_MSG_WHEEL_STATE, r->wheel, state);
        push(TIRE_MSG_WHEEL_AUX, r->wheel, aux);
    }
}

bool tire_port_can_receive(tire_can_frame_t *frame)
{
    static uint32_t head;
    if (head >= q_len) {
        head = 0U;
        q_len = 0U;
        return false;
    }
    *frame = queue[head++];
    return true;
}

int tire_port_can_send(const tire_can_frame_t *frame)
{
#ifdef MOCK_CAN_SILENT
    (void)frame;
    return 0;
#endif
    printf("%s %lu %08lX#", tx_tag, (unsigned long)now, (unsigned long)frame->id);
    for (uint32_t k = 0U; k < frame->dlc; k++) {
        printf("%02X", frame->data[k]);
    }
    printf("\n");
    return 0;
}
