; Get from a to b. Whether opening the door pays depends on the map: with corridor-near.map the
; door is 3 steps from a (open: 1 + 6, then 8 steps: 15 < 16 around), with corridor-far.map it is
; 6 steps away (1 + 12 + 8 = 21 > 16), so the optimal plans differ.
(define (problem corridor)
  (:domain gridworld)
  (:objects a b - place door1 - door)
  (:init (at a) (= (total-cost) 0))
  (:goal (visited b))
  (:metric minimize (total-cost)))
