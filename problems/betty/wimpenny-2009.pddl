; After Wimpenny et al. 2009 (PLoS ONE 4:e6471): the food, a medium and a long tool in horizontal
; tubes beyond beak reach, a short tool on the table: short -> medium -> long -> food.
; World: wimpenny-2009.yaml.
(define (problem wimpenny-2009)
  (:domain betty)
  (:objects base short-stick medium-stick long-stick meat)
  (:init (isBase base) (isTool short-stick) (isTool medium-stick) (isTool long-stick)
         (freeToBind base) (freeToBind short-stick) (freeToBind medium-stick)
         (freeToBind long-stick) (freeToBind meat)
         (freeToBeBound short-stick) (freeToBeBound medium-stick) (freeToBeBound long-stick)
         (freeToBeBound meat)
         (freeToBeUnbound base) (freeToBeUnbound short-stick) (freeToBeUnbound medium-stick)
         (freeToBeUnbound long-stick) (freeToBeUnbound meat)
         (= (total-cost) 0))
  (:goal (grabbed meat base))
  (:metric minimize (total-cost)))
