# Embedded use: only a C compiler; the checked-in kernels of generated/paper_s4 and the header
# runtime/include/sok3/model.h. `make run` builds and runs.
TOP ?= ../..
CC ?= cc
CFLAGS ?= -std=c11 -O2 -Wall -Wextra -ffp-contract=off

embedded: main.c $(TOP)/generated/paper_s4/sok3_paper_s4.c
	$(CC) $(CFLAGS) -I$(TOP)/runtime/include -I$(TOP)/generated/paper_s4 main.c $(TOP)/generated/paper_s4/sok3_paper_s4.c -lm -o $@

run: embedded
	./embedded

clean:
	rm -f embedded

.PHONY: run clean
