/* SPDX-License-Identifier: MIT */
/*
 * tire_node_tx.h - the node's output and status frames into their transmit
 * slots (tire_node_tx.c). Internal to the core.
 */
#ifndef TIRE_NODE_TX_H
#define TIRE_NODE_TX_H

#include "tire_node.h"

/* TireForces and TireResistance of wheel w into its transmit slots. */
void tire_node_queue_outputs(tire_node_t *node, uint32_t w);
/* The node status pages into their transmit slots: each page packed ahead
 * for this tick is copied when none of its values changed since, packed
 * again otherwise. */
void tire_node_queue_status(tire_node_t *node);
/* Packs status page `page` ahead of the status tick `ticks_ahead` ticks
 * from now (a TIRE_CAN_STATUS_PAGES-th of the status work per tick), with
 * the values it will carry then unless an event changes them, and clears
 * its changed mark. */
void tire_node_pack_status_ahead(tire_node_t *node, uint32_t page, uint32_t ticks_ahead);

#endif /* TIRE_NODE_TX_H */
